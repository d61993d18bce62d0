#pragma once
// A run's collisions as time intervals, read from its collisions.csv: what fig8_timeline and the
// standard plots contacts and collision_rate draw.
#include "render/FigureRequest.hpp"

#include <vector>

namespace fracviz::render {

struct CollisionInterval {
  long first = 0, second = 0;  // sphere ids; second: the wall's id when withWall
  bool withWall = false;
  double begin = 0, end = 0;   // s: t_begin, and t_end or, for a collision still going, the run's end
  bool finished = true;        // false: still going when the run ended (t_end nan)
};

// In the log's order. Throws std::runtime_error as ResultTable does.
std::vector<CollisionInterval> readCollisionIntervals(const FigureVariant& variant);

}  // namespace fracviz::render
