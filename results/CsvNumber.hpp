#pragma once
// Numbers in the CSV files: the shortest text that reads back to the same double (full precision),
// `nan` for NaN.
#include <string>

namespace fracviz {

void appendNumber(std::string& line, double x);
void appendNumber(std::string& line, long long x);

}  // namespace fracviz
