#include "render/CollisionIntervals.hpp"

#include "render/ResultTable.hpp"

#include <cmath>

namespace fracviz::render {

std::vector<CollisionInterval> readCollisionIntervals(const FigureVariant& variant) {
  const auto table = ResultTable::read(variant.directory / "collisions.csv");
  const auto first = table.numbers("first"), second = table.numbers("second"), wall = table.numbers("with_wall"),
             begin = table.numbers("t_begin"), end = table.numbers("t_end");
  const double runEnd = variant.duration();
  std::vector<CollisionInterval> out;
  out.reserve(table.rows());
  for (std::size_t i = 0; i < table.rows(); ++i)
    out.push_back({std::lround(first[i]), std::lround(second[i]), wall[i] != 0, begin[i],
                   std::isnan(end[i]) ? runEnd : end[i], !std::isnan(end[i])});
  return out;
}

}  // namespace fracviz::render
