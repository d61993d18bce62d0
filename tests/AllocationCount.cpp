// The replacement of the global operator new and delete behind tests/AllocationCount.hpp. In its
// own file, so that no call site sees malloc and free inlined (GCC's -Wmismatched-new-delete).
#include "AllocationCount.hpp"

#if FRACVIZ_COUNTS_ALLOCATIONS
#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<std::size_t> allocations{0};
}  // namespace

std::size_t fracviz::testing::allocationCount() { return allocations.load(); }

void* operator new(std::size_t size) {
  ++allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif
