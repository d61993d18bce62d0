#pragma once
// An allocator for the arrays that grow to hundreds of megabytes during a run (the collision log):
// a block of 2 MiB or more is aligned to 2 MiB and advised for transparent huge pages (Linux
// madvise(MADV_HUGEPAGE), honoured when /sys/kernel/mm/transparent_hugepage/enabled is "always" or
// "madvise"), so that the kernel maps it 2 MiB at a time rather than 4 KiB. Smaller blocks come
// from std::allocator as usual. Why: the first touch of each 4 KiB page is a page fault, and in a
// virtual machine one costs about 10 us (measured on the benchmark machine: docs/performance.md,
// "The collision log's pages"). A 216,000-sphere run logs 2.3 million collisions per 1000 steps (255 MB),
// and as the log doubled it touched twice that, one fifth of a two-thread step's time. Written by
// hand: the standard library has no such allocator or memory resource.
#include <cstddef>
#include <limits>
#include <memory>
#include <new>

namespace fracviz {

namespace largePages {
inline constexpr std::size_t size = std::size_t{2} << 20;  // the x86-64 huge page (also arm64 with 4 KiB pages)
inline constexpr std::size_t roundedUp(std::size_t bytes) { return (bytes + size - 1) / size * size; }
// Advises the kernel to back [block, block + bytes) by huge pages; only advice: where the system
// has none (not Linux, THP off) nothing happens.
void advise(void* block, std::size_t bytes) noexcept;
}  // namespace largePages

template <class T>
struct LargePageAllocator {
  using value_type = T;

  LargePageAllocator() = default;
  template <class U>
  constexpr LargePageAllocator(const LargePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > (std::numeric_limits<std::size_t>::max() - largePages::size) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < largePages::size) return std::allocator<T>{}.allocate(n);
    void* block = ::operator new(largePages::roundedUp(bytes), std::align_val_t{largePages::size});
    largePages::advise(block, largePages::roundedUp(bytes));
    return static_cast<T*>(block);
  }

  void deallocate(T* block, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < largePages::size)
      std::allocator<T>{}.deallocate(block, n);
    else
      ::operator delete(block, largePages::roundedUp(bytes), std::align_val_t{largePages::size});
  }

  friend bool operator==(const LargePageAllocator&, const LargePageAllocator&) noexcept { return true; }
};

}  // namespace fracviz
