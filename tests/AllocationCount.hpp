#pragma once
// Every allocation through operator new in engine_tests is counted (tests/AllocationCount.cpp
// replaces the global operator new), so a test can show that a loop allocates nothing. Not under
// AddressSanitizer, which keeps operator new for itself (and reports the replacement's frees as
// mismatched): there FRACVIZ_COUNTS_ALLOCATIONS is 0 and the tests that count are left out.
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define FRACVIZ_COUNTS_ALLOCATIONS 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FRACVIZ_COUNTS_ALLOCATIONS 0
#endif
#endif
#ifndef FRACVIZ_COUNTS_ALLOCATIONS
#define FRACVIZ_COUNTS_ALLOCATIONS 1
#endif

namespace fracviz::testing {

#if FRACVIZ_COUNTS_ALLOCATIONS
std::size_t allocationCount();
#endif

}  // namespace fracviz::testing
