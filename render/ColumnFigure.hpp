#pragma once
// fig5_column: the energy lost (eq48) by a column of np spheres falling on a plate, against np,
// one curve per law and the event-driven solver (the column study's energy_lost.csv).
#include "render/FigureRequest.hpp"

namespace fracviz::render {

void drawColumn(const FigureRequest& request);

}  // namespace fracviz::render
