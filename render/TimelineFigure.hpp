#pragma once
// fig8_timeline: every collision as a segment from its begin to its end time, one row per pair
// ("1-3", "1-5", ...), for two variants: the first dashed, the second solid (collisions.csv).
// Segments of the same variant that overlap in time are collisions in progress together.
#include "render/FigureRequest.hpp"

namespace fracviz::render {

void drawTimeline(const FigureRequest& request);

}  // namespace fracviz::render
