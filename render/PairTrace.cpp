#include "render/PairTrace.hpp"

#include "render/ResultTable.hpp"

#include <stdexcept>

namespace fracviz::render {

double PairTrace::lastContact() const {
  for (std::size_t i = time.size(); i-- > 0;)
    if (inCollision[i]) return time[i];
  return time.empty() ? 0.0 : time.back();
}

PairTrace readPairTrace(const FigureVariant& variant) {
  const auto& trace = variant.resolved.at("output").at("trace");
  if (!trace.is_array() || trace.empty())
    throw std::runtime_error("variant " + variant.name + " traces no pair (output.trace)");
  PairTrace out;
  out.pair = std::to_string(trace[0][0].get<int>()) + "-" + std::to_string(trace[0][1].get<int>());

  const auto table = ResultTable::read(variant.directory / "timeseries.csv");
  const auto& pair = table.text("pair");
  const auto time = table.numbers("time"), overlap = table.numbers("overlap"),
             velocity = table.numbers("normal_velocity"), force = table.numbers("normal_force"),
             inCollision = table.numbers("in_collision");
  for (std::size_t i = 0; i < table.rows(); ++i) {
    if (pair[i] != out.pair) continue;
    out.time.push_back(time[i]);
    out.overlap.push_back(overlap[i]);
    out.velocity.push_back(velocity[i]);
    out.force.push_back(force[i]);
    out.inCollision.push_back(inCollision[i] != 0);
  }
  if (out.time.empty())
    throw std::runtime_error((variant.directory / "timeseries.csv").string() + ": no rows of pair " + out.pair);
  return out;
}

}  // namespace fracviz::render
