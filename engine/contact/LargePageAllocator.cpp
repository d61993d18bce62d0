#include "engine/contact/LargePageAllocator.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace fracviz::largePages {

void advise(void* block, std::size_t bytes) noexcept {
#if defined(MADV_HUGEPAGE)
  (void)madvise(block, bytes, MADV_HUGEPAGE);  // fails only where THP is unsupported: then 4 KiB pages, as without it
#else
  (void)block;
  (void)bytes;
#endif
}

}  // namespace fracviz::largePages
