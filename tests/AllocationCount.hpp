#pragma once
// Every allocation through operator new in engine_tests is counted (tests/AllocationCount.cpp
// replaces the global operator new), so a test can show that a loop allocates nothing.
#include <cstddef>

namespace fracviz::testing {

std::size_t allocationCount();

}  // namespace fracviz::testing
