#pragma once
// One traced pair's history in a run (timeseries.csv, output.trace): overlap, its rate and the
// normal force at every frame. The two-body figures (Figs. 2-4) are drawn from it.
#include "render/FigureRequest.hpp"

#include <string>
#include <vector>

namespace fracviz::render {

struct PairTrace {
  std::string pair;  // "1-2"
  std::vector<double> time, overlap, velocity, force;  // s, m, m/s (> 0 approaching), N
  std::vector<bool> inCollision;
  double lastContact() const;  // the last time in collision; the last time if it never was
};

// The first pair of the variant's output.trace. Throws std::runtime_error naming the file.
PairTrace readPairTrace(const FigureVariant& variant);

}  // namespace fracviz::render
