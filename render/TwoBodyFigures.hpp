#pragma once
// The two-body figures of the paper, drawn from the runs' traced pair (docs/figures.md):
//   fig2_fractional_alpha: overlap, relative velocity and force vs time (rows) for a < 0,
//                          0 <= a <= 1 and a > 1 (columns), one curve per a;
//   fig3_maps:             velocity-overlap, force-overlap and force-velocity maps (rows), same columns;
//   fig4_laws:             overlap, relative velocity and force vs time, one curve per law (Table 1).
#include "render/FigureRequest.hpp"

namespace fracviz::render {

void drawFractionalAlpha(const FigureRequest& request);
void drawMaps(const FigureRequest& request);
void drawLaws(const FigureRequest& request);

}  // namespace fracviz::render
