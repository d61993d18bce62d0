#pragma once
// fig7_velocities: one particle's linear and angular velocity components vs time (particles.csv),
// for two variants: the first dashed, the second solid (Fig. 7: a = 0.01 dashed, a = 0.97 solid).
#include "render/FigureRequest.hpp"

namespace fracviz::render {

void drawVelocities(const FigureRequest& request);

}  // namespace fracviz::render
