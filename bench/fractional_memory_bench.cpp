// Cost per step of the fractional memory, exact sums (engine/laws/fractional/FractionalMemory) against the fast
// sum-of-exponentials memory (engine/laws/fractional/FastFractionalMemory), as a function of the contact's age.
// One "step" = the evaluations of an RK4 step (4 trial points) + one commit, on a contact held at
// zeta = z0 (1 + 0.03 sin(2 pi t / P)), dt = 1e-6 s. Medians over repeats, ns per step.
// Built by bench/CMakeLists.txt as fracviz_fractional_memory_bench; results: docs/performance.md,
// "The fractional memory's cost".
//   fractional_memory_bench [a]      (default a = 0.3)
#include "engine/laws/fractional/FastFractionalMemory.hpp"
#include "engine/laws/fractional/FractionalMemory.hpp"
#include "engine/laws/fractional/SumOfExponentials.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <vector>

using namespace fracviz;

namespace {

constexpr double dt = 1e-6;

NormalSample held(double t) {
  const double z0 = 1e-6, w = 2 * std::numbers::pi / 1e-3;
  return NormalSample{t, z0 * (1 + 0.03 * std::sin(w * t)), z0 * 0.03 * w * std::cos(w * t)};
}

volatile double sink = 0;

// ns per step of a memory `age` steps old: each repeat times `timed` steps on a copy of it (the copy
// untimed), so every repeat starts at the same age; the age grows by at most 2% while timed.
// (A run takes about 30 s, most of it the exact memory at age 1e5.)
template <class Memory>
double nsPerStep(const Memory& base, long age) {
  const long timed = std::clamp(age / 50, 2L, 50L);
  const long repeats = std::max(7L, 4000 / timed);
  std::vector<double> samples;
  for (long r = 0; r < repeats; ++r) {
    Memory memory = base;
    long n = age;
    const auto start = std::chrono::steady_clock::now();
    double sum = 0;
    for (long k = 0; k < timed; ++k, ++n) {
      const double t0 = static_cast<double>(n) * dt;
      const StepSpan span{t0, t0 + dt};
      for (double f : {0.0, 0.5, 0.5, 1.0}) sum += memory.evaluate(held(t0 + f * dt), span);  // RK4 stages
      memory.append(held(t0 + dt));
    }
    const auto stop = std::chrono::steady_clock::now();
    sink = sink + sum;
    samples.push_back(std::chrono::duration<double, std::nano>(stop - start).count() / static_cast<double>(timed));
  }
  std::nth_element(samples.begin(), samples.begin() + static_cast<long>(samples.size() / 2), samples.end());
  return samples[samples.size() / 2];
}

// A memory of the held contact, `age` steps old.
template <class Memory>
Memory aged(Memory memory, long age) {
  for (long n = 1; n <= age; ++n) memory.append(held(static_cast<double>(n) * dt));
  return memory;
}

}  // namespace

int main(int argc, char** argv) {
  const double a = argc > 1 ? std::atof(argv[1]) : 0.3;
  if (!FastFractionalMemory::available(a)) {
    std::fprintf(stderr, "a = %g: no fast memory (needs -1 < a < 2, a != 0, 1)\n", a);
    return 2;
  }
  const auto kernel = std::make_shared<const SumOfExponentials>(FastFractionalMemory::kernelExponent(a));
  std::printf("fractional memory, a = %g, %zu exponentials; ns per step (4 evaluations + 1 commit), median\n", a,
              kernel->size());
  std::printf("%10s %14s %14s %8s\n", "age", "exact", "fast", "ratio");
  for (long age : {100L, 1000L, 10000L, 100000L}) {
    const NormalSample begin = held(0.0);
    const FractionalMemory exact = aged(FractionalMemory(a, FractionalScheme::L1, begin), age);
    const FastFractionalMemory fast = aged(FastFractionalMemory(a, FractionalScheme::L1, begin, kernel), age);
    const double e = nsPerStep(exact, age), f = nsPerStep(fast, age);
    std::printf("%10ld %14.0f %14.0f %8.1f\n", age, e, f, e / f);
  }
  return 0;
}
