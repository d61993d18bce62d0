#include "engine/laws/fractional/ConversionDegreeRule.hpp"

#include <algorithm>
#include <cmath>

namespace fracviz {

double ConversionDegreeRule::at(int clusterSize) const {
  const double nc = clusterSize;
  double a = base;
  switch (kind) {
    case Kind::Constant: return base;
    case Kind::Scale: a = base * (1 + std::exp(-nc)) / (1 + std::exp(-2.0)); break;
    case Kind::Derivative: a = base + slope * ((nc - 2) + std::exp(-2.0) - std::exp(-nc)); break;
  }
  return std::min(a, ceiling);
}

std::string_view toString(ConversionDegreeRule::Kind kind) {
  switch (kind) {
    case ConversionDegreeRule::Kind::Constant: return "constant";
    case ConversionDegreeRule::Kind::Scale: return "scale";
    case ConversionDegreeRule::Kind::Derivative: return "derivative";
  }
  return "?";
}

}  // namespace fracviz
