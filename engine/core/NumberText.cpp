#include "engine/core/NumberText.hpp"

#include <charconv>
#include <cmath>

namespace fracviz {

std::string formatNumber(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char text[64];
  const auto result = std::to_chars(text, text + sizeof text, x);  // shortest round trip: 3924, 2e-06
  return std::string(text, result.ptr);
}

}  // namespace fracviz
