// The fast memory on a fixed time step (engine/laws/fractional/FixedStepMemory), as the packing engine keeps it,
// against the fast memory it specialises (engine/laws/fractional/FastFractionalMemory) and the exact sums
// (engine/laws/fractional/FractionalMemory), fed the same points: a contact begun inside a step and held on.
#include "engine/laws/fractional/FastFractionalMemory.hpp"
#include "engine/laws/fractional/FixedStepMemory.hpp"
#include "engine/laws/fractional/FractionalMemory.hpp"
#include "engine/core/StateArchive.hpp"
#include "engine/laws/fractional/SumOfExponentials.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

using namespace fracviz;

namespace {

constexpr double step = 1e-6;

// zeta = z0 (1 - exp(-(t - tb)/tau)) (1 + 0.03 sin(2 pi t / P)): zero at the begin, then held.
NormalSample held(double t) {
  const double tb = 0.37 * step, z0 = 1e-6, tau = 2e-5, period = 1e-3, w = 2 * std::numbers::pi / period;
  const double ramp = -std::expm1(-(t - tb) / tau), wave = 1 + 0.03 * std::sin(w * t);
  const double rate = z0 * (std::exp(-(t - tb) / tau) / tau * wave + ramp * 0.03 * w * std::cos(w * t));
  return NormalSample{t, z0 * ramp * wave, rate};
}

// The law's constants with the kernel a scene of `horizon` seconds gets (delta 1e-7 s, below the step).
std::shared_ptr<const FastFractionalMemory::Constants> lawConstants(double a, FractionalScheme scheme, double horizon) {
  auto kernel = std::make_shared<const SumOfExponentials>(FastFractionalMemory::kernelExponent(a),
                                                          SumOfExponentials::defaultDelta, horizon);
  return std::make_shared<const FastFractionalMemory::Constants>(a, scheme, std::move(kernel));
}

// A record and its accumulators, in storage of the size the memory asks for.
struct Storage {
  explicit Storage(const FixedStepMemory& m) : words(m.recordBytes() / sizeof(double)) {}
  FixedStepMemory::Record& record() { return *reinterpret_cast<FixedStepMemory::Record*>(words.data()); }
  std::vector<double> words;
};

}  // namespace

TEST_CASE("fixed-step memory: a contact begun inside a step and held for 1e5 steps, the fast memory's forces and within 1e-6 of the exact sums") {
  const int steps = 100000;
  for (double a : {0.3, 0.7, 1.5, -0.5}) {
    for (FractionalScheme scheme : {FractionalScheme::L1, FractionalScheme::Paper}) {
      if (scheme == FractionalScheme::Paper && a != 0.3) continue;
      const auto constants = lawConstants(a, scheme, 0.2);
      const FixedStepMemory fixed(*constants, step);
      Storage storage(fixed);
      FixedStepMemory::Record& r = storage.record();
      const NormalSample begin = held(0.37 * step);
      fixed.begin(r, begin);
      FastFractionalMemory fast(constants, begin);
      FractionalMemory exact(a, scheme, begin);
      // Every point against the fast memory; the exact sums at ~60 points spread logarithmically over
      // the contact's age (each costs O(age)), and at the end.
      std::vector<int> checks;
      for (double x = 1; x < steps; x *= 1.2) checks.push_back(static_cast<int>(x));
      checks.push_back(steps);
      double peak = 0, worstFast = 0, worstExact = 0, endError = 0;
      std::size_t next = 0;
      for (int n = 1; n <= steps; ++n) {
        const double t = n * step;
        const NormalSample s = held(t);
        const StepSpan span{n == 1 ? begin.t : t - step, t};
        const double reference = fast.evaluate(s, span);
        const double force = fixed.advance(r, s, span);
        peak = std::max(peak, std::abs(reference));
        worstFast = std::max(worstFast, std::abs(force - reference));
        if (next < checks.size() && n == checks[next]) {
          while (next < checks.size() && checks[next] == n) ++next;
          const double truth = exact.evaluate(s, span);
          worstExact = std::max(worstExact, std::abs(force - truth));
          if (n == steps) endError = std::abs(force - truth) / std::abs(truth);
        }
        fast.append(s);
        exact.append(s);
      }
      REQUIRE(fixed.committed(r) == static_cast<std::uint64_t>(steps) + 1);
      INFO("a = " << a << (scheme == FractionalScheme::Paper ? " (paper)" : "") << ", " << fixed.exponentials()
                  << " exponentials: max |F - F_fast| / max |F| " << worstFast / peak << ", max |F - F_exact| / max |F| "
                  << worstExact / peak << ", at the end " << endError);
      // Two kernels, each within 1e-9 of t^-alpha: the forces differ by about that much.
      CHECK(worstFast / peak < 1e-8);
      CHECK(worstExact / peak < 1e-6);
      CHECK(endError < 1e-6);
    }
  }
}

TEST_CASE("fixed-step memory: its kernel starts at two steps, so a record is smaller than the law's state") {
  const auto constants = lawConstants(0.3, FractionalScheme::L1, 1e-3);  // a 1000-step scene
  const FixedStepMemory fixed(*constants, step);
  // Ranges 1e4 (the law's) and 500 (the fixed step's): 29 and 21 exponentials.
  CHECK(fixed.exponentials() == SumOfExponentials(0.3, 2 * step, 1e-3).size());
  CHECK(fixed.exponentials() + 6 <= constants->kernel->size());
  CHECK(fixed.constants().kernel->delta() == 2 * step);
  CHECK(fixed.constants().kernel->horizon() == 1e-3);
  // 0 < a < 1 with the L1 scheme: the compact record, 21 accumulators and the points' three lanes,
  // three cache lines.
  CHECK(fixed.compact());
  CHECK(fixed.lanes() == 24);
  CHECK(fixed.recordBytes() == 192);
  // Another range or scheme: a header line, then the accumulators and zeros to whole blocks.
  for (const auto& [a, scheme] : {std::pair{0.3, FractionalScheme::Paper}, std::pair{1.5, FractionalScheme::L1},
                                  std::pair{-0.5, FractionalScheme::L1}}) {
    const FixedStepMemory general(*lawConstants(a, scheme, 1e-3), step);
    CHECK_FALSE(general.compact());
    CHECK(general.lanes() == 8 * ((general.exponentials() + 7) / 8));
    CHECK(general.recordBytes() == 64 + 8 * general.lanes());
  }
  CHECK(fixed.step() == step);

  // The kernel's delta must not exceed the step (else FastFractionalMemory keeps more than two
  // points), and the horizon must be beyond two steps.
  CHECK(FixedStepMemory::fits(*constants, 1e-7));
  CHECK_FALSE(FixedStepMemory::fits(*constants, 5e-8));
  CHECK_FALSE(FixedStepMemory::fits(*constants, 5e-4));
  CHECK_FALSE(FixedStepMemory::fits(*constants, std::nan("")));
  CHECK_THROWS_AS(FixedStepMemory(*constants, 5e-8), std::invalid_argument);

  // A point that is not a step after the last one is a caller's error.
  Storage storage(fixed);
  fixed.begin(storage.record(), held(0.37 * step));
  fixed.advance(storage.record(), held(step), StepSpan{0.37 * step, step});
  CHECK_THROWS_AS(fixed.advance(storage.record(), held(2.5 * step), StepSpan{step, 2.5 * step}), std::logic_error);
}

TEST_CASE("fixed-step memory: each processor's version of the accumulators' pass agrees with the sums in long double, and all give the same bits") {
  // Kernel-like factors: weights and accumulators of both signs over many decades, decays in (0, 1).
  std::uint64_t seed = 0x9e3779b97f4a7c15u;
  auto uniform = [&seed] {  // splitmix64, in [0, 1)
    std::uint64_t z = (seed += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  for (const bool flat : {false, true}) {  // flat: the versions for ramp 0 only
    const auto versions = fixedStep::sumAndFoldVersions(flat);
    const auto general = fixedStep::sumAndFoldVersions(false);  // the flat ones' twins, lane for lane
    REQUIRE(!versions.empty());
    REQUIRE(general.size() == versions.size());
    CHECK(versions.back() == fixedStep::sumAndFoldHere(flat));
    for (std::size_t blocks : {1, 2, 3, 9}) {
      const std::size_t n = 8 * blocks;
      std::vector<double> factors(4 * n), start(n);
      for (std::size_t i = 0; i < n; ++i) {
        factors[i] = (uniform() - 0.3) * std::pow(10.0, 8 * uniform());  // weight
        factors[n + i] = uniform();                                       // decay
        factors[2 * n + i] = uniform() * 1e-6;                            // flat
        factors[3 * n + i] = uniform() * 1e-12;                           // sloped
        start[i] = (uniform() - 0.5) * std::pow(10.0, -12 * uniform());
      }
      for (double ramp : flat ? std::vector{0.0} : std::vector{0.0, 3.7e4}) {
        const double constant = 2.5e-3;
        long double sum = 0, magnitude = 0;
        std::vector<long double> folded(n);
        for (std::size_t i = 0; i < n; ++i) {
          sum += static_cast<long double>(factors[i]) * start[i];
          magnitude += std::abs(static_cast<long double>(factors[i]) * start[i]);
          folded[i] = static_cast<long double>(start[i]) * factors[n + i] +
                      (static_cast<long double>(constant) * factors[2 * n + i] - static_cast<long double>(ramp) * factors[3 * n + i]);
        }
        for (std::size_t v = 0; v < versions.size(); ++v) {
          INFO((flat ? "flat " : "") << "version " << v << " of " << versions.size() << ", " << blocks << " blocks, ramp "
                                     << ramp);
          std::vector<double> h = start;
          const double history = versions[v](h.data(), factors.data(), blocks, constant, ramp);
          CHECK(std::abs(history - static_cast<double>(sum)) <= 4.0 * static_cast<double>(n) * 1.2e-16 * static_cast<double>(magnitude));
          for (std::size_t i = 0; i < n; ++i) {
            const long double bound = 4 * 1.2e-16L * (std::abs(static_cast<long double>(start[i]) * factors[n + i]) +
                                                     constant * factors[2 * n + i] + ramp * factors[3 * n + i]);
            REQUIRE(std::abs(h[i] - folded[i]) <= bound);
          }
          if (flat) {  // the same bits as the general version on ramp 0
            std::vector<double> other = start;
            CHECK(general[v](other.data(), factors.data(), blocks, constant, 0.0) == history);
            CHECK(other == h);
          }
          if (v > 0) {  // the same bits as the portable version (SSE2 on x86-64)
            std::vector<double> portable = start;
            CHECK(versions[0](portable.data(), factors.data(), blocks, constant, ramp) == history);
            CHECK(portable == h);
          }
        }
      }
    }
  }
}

TEST_CASE("fixed-step memory: save and restore continue bit-identically") {
  // Saved at its begin, after its first point and later: the compact record (0.3) keeps its times
  // only for the first two.
  for (const auto& [a, saveAt] : {std::pair{0.3, 1}, std::pair{0.3, 2}, std::pair{0.3, 2000}, std::pair{1.4, 2000},
                                  std::pair{-0.5, 2000}}) {
    const FixedStepMemory fixed(*lawConstants(a, FractionalScheme::L1, 1e-2), step);
    Storage original(fixed), restored(fixed);
    fixed.begin(original.record(), held(0.37 * step));
    int n = 1;
    for (; n < saveAt; ++n)
      fixed.advance(original.record(), held(n * step), StepSpan{(n - 1) * step, n * step});
    StateWriter out;
    fixed.save(original.record(), out);
    fixed.begin(restored.record(), held(0.5));  // begun elsewhere, then restored from the bytes
    StateReader in(out.bytes());
    fixed.restore(restored.record(), in);
    in.expectEnd();
    StateWriter again;
    fixed.save(restored.record(), again);
    CHECK(again.bytes() == out.bytes());
    INFO("a = " << a << ", saved after " << saveAt - 1 << " points");
    CHECK(fixed.committed(restored.record()) == static_cast<std::uint64_t>(saveAt));
    for (; n < 3000; ++n) {
      const NormalSample s = held(n * step);
      const StepSpan span{(n - 1) * step, n * step};
      REQUIRE(std::bit_cast<std::uint64_t>(fixed.advance(restored.record(), s, span)) ==
              std::bit_cast<std::uint64_t>(fixed.advance(original.record(), s, span)));
    }
  }
  // A state of another kernel size is refused.
  const FixedStepMemory longer(*lawConstants(0.3, FractionalScheme::L1, 1.0), step), shorter(*lawConstants(0.3, FractionalScheme::L1, 1e-3), step);
  REQUIRE(longer.exponentials() != shorter.exponentials());
  Storage a(longer), b(shorter);
  longer.begin(a.record(), held(0.37 * step));
  StateWriter out;
  longer.save(a.record(), out);
  StateReader in(out.bytes());
  CHECK_THROWS_AS(shorter.restore(b.record(), in), StateArchiveError);
}
