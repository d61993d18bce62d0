#pragma once
// A number as messages write it: the shortest text that reads back the same (2e-06, 0.1).
#include <string>

namespace fracviz {

std::string formatNumber(double x);

}  // namespace fracviz
