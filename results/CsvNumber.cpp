#include "results/CsvNumber.hpp"

#include <charconv>
#include <cmath>

namespace fracviz {

void appendNumber(std::string& line, double x) {
  if (std::isnan(x)) {
    line += "nan";
    return;
  }
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);  // shortest round trip; "inf"
  line.append(buffer, result.ptr);
}

void appendNumber(std::string& line, long long x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  line.append(buffer, result.ptr);
}

}  // namespace fracviz
