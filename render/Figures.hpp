#pragma once
// The paper's figures and the standard plots by name (docs/figures.md): each draws request.png and writes request.csv
// from the result files of the runs it names.
#include "render/FigureRequest.hpp"

namespace fracviz::render {

// Throws std::invalid_argument for an unknown name, std::runtime_error for missing result data.
void drawFigure(const FigureRequest& request);

}  // namespace fracviz::render
