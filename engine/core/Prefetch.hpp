#pragma once
// A hint that bytes [at, at + bytes) (bytes > 0) will be read soon: every cache line they touch is
// fetched, wherever they start. A constant `bytes` unrolls to one prefetch per line and one for the
// last byte. Always inlined: GCC 12 takes an out-of-line function whose only statements are
// prefetches for one without side effects and deletes its calls (docs/performance.md, "The record
// prefetch").
#include <cstddef>

namespace fracviz {

[[gnu::always_inline]] inline void prefetchBytes(const void* at, std::size_t bytes) {
  const char* first = static_cast<const char*>(at);
  for (std::size_t k = 0; k < bytes; k += 64) __builtin_prefetch(first + k);
  __builtin_prefetch(first + bytes - 1);  // the last line, when the bytes do not start on a line
}

}  // namespace fracviz
