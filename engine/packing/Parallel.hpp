#pragma once
// OpenMP pragmas that vanish in a build without OpenMP (the fuzz build with clang and no libomp),
// so that -Wunknown-pragmas stays quiet there. Use: FRACVIZ_OMP(omp parallel for schedule(static)).
// The engine's parallel loops write each result from one iteration only and sum in a fixed order,
// so their results do not depend on the thread count (engine/packing/PackingWorld.hpp).
#ifdef _OPENMP
#include <omp.h>
#define FRACVIZ_OMP(directive) _Pragma(#directive)
#else
#define FRACVIZ_OMP(directive)
#endif

namespace fracviz {

// Threads an engine loop uses for `requested` (0: OpenMP's default, OMP_NUM_THREADS); 1 without OpenMP.
inline int threadsFor(int requested) {
#ifdef _OPENMP
  return requested > 0 ? requested : omp_get_max_threads();
#else
  (void)requested;
  return 1;
#endif
}

// The threads of the current parallel region (1 outside one).
inline int teamSize() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

inline int currentThread() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

}  // namespace fracviz
