// The fast fractional memory (engine/laws/fractional/FastFractionalMemory, docs/numerics.md "Fast memory") against
// the exact sums (engine/laws/fractional/FractionalMemory) and the kernel's sum of exponentials against t^(-alpha).
#include "TwoBody.hpp"
#include "engine/laws/fractional/FastFractionalMemory.hpp"
#include "engine/laws/fractional/FractionalLaw.hpp"
#include "engine/laws/fractional/FractionalMemory.hpp"
#include "engine/core/StateArchive.hpp"
#include "engine/laws/fractional/SumOfExponentials.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

using namespace fracviz;
using namespace fracviz::testing;

namespace {

// A law whose collisions keep an exact and a fast memory side by side, fed the same committed
// points; the world moves with the exact force. At every commit both forces at the committed point
// are recorded (span: the step that ended there).
struct TwinRecord {
  std::vector<double> t, exact, fast;
};

class TwinLaw final : public NormalLaw {
 public:
  TwinLaw(double k, double c, double a, TwinRecord& record)
      : exact_(std::make_shared<FractionalLaw>(k, c, a, FractionalScheme::L1, FractionalMemoryChoice::Exact)),
        fast_(std::make_shared<FractionalLaw>(k, c, a, FractionalScheme::L1, FractionalMemoryChoice::Fast)),
        record_(record) {}
  std::string name() const override { return "twin fractional"; }

 private:
  class State final : public NormalLawState {
   public:
    State(std::unique_ptr<NormalLawState> exact, std::unique_ptr<NormalLawState> fast, TwinRecord& record, double tb)
        : exact_(std::move(exact)), fast_(std::move(fast)), record_(record), last_(tb) {}
    double force(const NormalSample& s, const StepSpan& span) const override { return exact_->force(s, span); }
    void commit(const NormalSample& s) override {
      const StepSpan span{last_, s.t};
      record_.t.push_back(s.t);
      record_.exact.push_back(exact_->force(s, span));
      record_.fast.push_back(fast_->force(s, span));
      exact_->commit(s);
      fast_->commit(s);
      last_ = s.t;
    }
    void save(StateWriter&) const override {}
    void restore(StateReader&) override {}

   private:
    std::unique_ptr<NormalLawState> exact_, fast_;
    TwinRecord& record_;
    double last_;
  };
  std::unique_ptr<NormalLawState> start(const NormalSample& b, const CollisionContext& context) const override {
    return std::make_unique<State>(exact_->begin(b, context), fast_->begin(b, context), record_, b.t);
  }
  std::shared_ptr<FractionalLaw> exact_, fast_;
  TwinRecord& record_;
};

// A contact held for many steps: zeta = z0 (1 - exp(-t/tau)) (1 + 0.03 sin(2 pi t / P)), zeta(0) = 0.
NormalSample held(double t) {
  const double z0 = 1e-6, tau = 2e-5, period = 1e-3, w = 2 * std::numbers::pi / period;
  const double ramp = -std::expm1(-t / tau), wave = 1 + 0.03 * std::sin(w * t);
  const double rate = z0 * (std::exp(-t / tau) / tau * wave + ramp * 0.03 * w * std::cos(w * t));
  return NormalSample{t, z0 * ramp * wave, rate};
}

// The committed times of a contact held for `steps` steps of nominal dt = 1e-6 s: uniform, or
// irregular (steps of 0.3 to 1.7 dt, every 97th split by an "event" at 1e-9 dt before its end,
// every 89th split at 1e-9 dt after its start).
std::vector<double> heldTimes(int steps, bool irregular) {
  const double dt = 1e-6;
  std::vector<double> t{0.0};
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> factor(0.3, 1.7);
  for (int n = 1; n <= steps; ++n) {
    const double h = irregular ? dt * factor(random) : dt;
    const double from = t.back();
    if (irregular && n % 97 == 0)
      t.push_back(from + h * (1 - 1e-9));
    else if (irregular && n % 89 == 0)
      t.push_back(from + h * 1e-9);
    t.push_back(from + h);
  }
  return t;
}

}  // namespace

TEST_CASE("sum of exponentials: relative error below its bound on [delta, horizon]") {
  // The default range (1e9) and the shorter horizons a scene's duration gives (1e3 to 1e6).
  // The trapezoidal sum's counts: floor(ln(28 R) / 0.4) + 1 nodes from s = 28/delta down to 1/horizon,
  // + 6 Gauss nodes below. The balanced truncation keeps at least 8 fewer at every range and alpha.
  const std::vector<std::pair<double, std::size_t>> ranges{{1e9, 67}, {1e6, 49}, {1e4, 38}, {1e3, 32}};
  for (const auto& [range, count] : ranges)
    for (double alpha : {FastFractionalMemory::smallestExponent, 0.02, 0.3, 0.3197, 0.5, 0.7, 0.98, 1 - 1e-9}) {
      const SumOfExponentials soe(alpha, SumOfExponentials::defaultDelta, SumOfExponentials::defaultDelta * range);
      CHECK(soe.size() + 8 <= count);
      // Positive weights and rates: the sum never cancels, so the accumulators' rounding is not amplified.
      for (std::size_t i = 0; i < soe.size(); ++i) {
        CHECK(soe.weights()[i] > 0);
        CHECK(soe.rates()[i] > 0);
      }
      double worst = 0;
      const int points = 20000;
      const double logRange = std::log(soe.horizon() / soe.delta());
      for (int k = 0; k <= points; ++k) {
        const double t = soe.delta() * std::exp(logRange * k / points);
        worst = std::max(worst, std::abs(soe(t) * std::pow(t, alpha) - 1.0));
      }
      INFO("range " << range << ", alpha = " << alpha << ": max relative error " << worst);
      CHECK(worst < SumOfExponentials::bound);
    }
}

TEST_CASE("fast memory: the Table 1 fractional collision, force within 1e-6 of the exact sums at every committed point") {
  for (int n : {50, 100}) {  // dt = t_c / n
    TwoBody p;
    p.timeStep = 1e-4 / n;
    TwinRecord twin;
    auto w = makeTwoBody(p, std::make_shared<TwinLaw>(5225, 0.297, 0.3197, twin));
    firstCollision(*w, 1e-2);
    REQUIRE(twin.t.size() > static_cast<std::size_t>(n));
    double peak = 0, worst = 0;
    for (double f : twin.exact) peak = std::max(peak, std::abs(f));
    for (std::size_t i = 0; i < twin.t.size(); ++i) worst = std::max(worst, std::abs(twin.fast[i] - twin.exact[i]));
    INFO("n = " << n << ": " << twin.t.size() << " committed points, max |F_fast - F_exact| / max |F_exact| = " << worst / peak);
    CHECK(worst / peak < 1e-6);

    // The same collision moved by each memory: t_c and e.
    auto run = [&](FractionalMemoryChoice memory) {
      auto world = makeTwoBody(p, std::make_shared<FractionalLaw>(5225, 0.297, 0.3197, FractionalScheme::L1, memory));
      return firstCollision(*world, 1e-2);
    };
    const CollisionRecord exact = run(FractionalMemoryChoice::Exact), fast = run(FractionalMemoryChoice::Fast);
    INFO("t_c " << exact.collisionalTime() << " / " << fast.collisionalTime() << ", e " << exact.restitution() << " / "
                << fast.restitution());
    CHECK(std::abs(fast.collisionalTime() - exact.collisionalTime()) < 1e-7 * exact.collisionalTime());
    CHECK(std::abs(fast.restitution() - exact.restitution()) < 1e-7 * exact.restitution());
  }
}

TEST_CASE("fast memory: a contact held for 1e5 steps, force within 1e-6 of the exact sums along the way and at the end") {
  const int steps = 100000;
  for (bool irregular : {false, true}) {
    const std::vector<double> times = heldTimes(steps, irregular);
    for (double a : {0.3, 0.7, 1.5, -0.5}) {
      for (FractionalScheme scheme : {FractionalScheme::L1, FractionalScheme::Paper}) {
        if (scheme == FractionalScheme::Paper && a != 0.3) continue;
        const NormalSample begin = held(0.0);
        FractionalMemory exact(a, scheme, begin);
        FastFractionalMemory fast(a, scheme, begin,
                                  std::make_shared<SumOfExponentials>(FastFractionalMemory::kernelExponent(a)));
        // Checked at ~60 points spread logarithmically over the contact's age, and at the end; at
        // each, at a trial point half a step beyond the last commit and at the next commit itself.
        std::vector<std::size_t> checks;
        for (double x = 1; x < static_cast<double>(times.size()); x *= 1.2) checks.push_back(static_cast<std::size_t>(x));
        checks.push_back(times.size() - 1);
        std::vector<double> exactForces, fastForces;
        std::size_t next = 0;
        for (std::size_t i = 1; i < times.size(); ++i) {
          if (next < checks.size() && i == checks[next]) {
            while (next < checks.size() && checks[next] == i) ++next;
            const double last = times[i - 1];
            for (double t : {0.5 * (last + times[i]), times[i]}) {
              const NormalSample s = held(t);
              const StepSpan span{last, times[i]};
              exactForces.push_back(exact.evaluate(s, span));
              fastForces.push_back(fast.evaluate(s, span));
            }
          }
          exact.append(held(times[i]));
          fast.append(held(times[i]));
        }
        REQUIRE(fast.size() == times.size());
        REQUIRE(exact.size() == times.size());
        CHECK(fast.windowSize() <= 3);  // bounded: the commits of the last 1e-7 s
        CHECK(fast.earlyFolds() == 0);
        double peak = 0, worst = 0;
        for (double f : exactForces) peak = std::max(peak, std::abs(f));
        for (std::size_t k = 0; k < exactForces.size(); ++k)
          worst = std::max(worst, std::abs(fastForces[k] - exactForces[k]));
        const double endError = std::abs(fastForces.back() - exactForces.back()) / std::abs(exactForces.back());
        INFO((irregular ? "irregular" : "uniform") << " steps, a = " << a << (scheme == FractionalScheme::Paper ? " (paper)" : "")
                                                   << ": max error / max |F| " << worst / peak << ", at the end "
                                                   << endError << " (F = " << exactForces.back() << ")");
        CHECK(worst / peak < 1e-6);
        CHECK(endError < 1e-6);
      }
    }
  }
}

TEST_CASE("fast memory: save and restore continue bit-identically") {
  for (double a : {0.3, 1.4, -0.5}) {
    const auto kernel = std::make_shared<SumOfExponentials>(FastFractionalMemory::kernelExponent(a));
    const std::vector<double> times = heldTimes(3000, true);
    FastFractionalMemory original(a, FractionalScheme::L1, held(0.0), kernel);
    std::size_t i = 1;
    for (; i < 2000; ++i) original.append(held(times[i]));
    StateWriter out;
    original.save(out);
    // A memory begun elsewhere, restored from the bytes.
    FastFractionalMemory restored(a, FractionalScheme::L1, held(1.0), kernel);
    StateReader in(out.bytes());
    restored.restore(in);
    in.expectEnd();
    StateWriter again;
    restored.save(again);
    CHECK(again.bytes() == out.bytes());
    for (; i < times.size(); ++i) {
      const NormalSample s = held(times[i]);
      const StepSpan span{times[i - 1], times[i]};
      REQUIRE(std::bit_cast<std::uint64_t>(restored.evaluate(s, span)) == std::bit_cast<std::uint64_t>(original.evaluate(s, span)));
      original.append(s);
      restored.append(s);
    }
  }
  // A truncated or foreign state is refused.
  const auto kernel = std::make_shared<SumOfExponentials>(0.3);
  FastFractionalMemory m(0.3, FractionalScheme::L1, held(0.0), kernel);
  FractionalMemory exact(0.3, FractionalScheme::L1, held(0.0));
  StateWriter foreign;
  exact.save(foreign);
  StateReader in(foreign.bytes());
  CHECK_THROWS_AS(m.restore(in), StateArchiveError);
}

TEST_CASE("fast memory: default where available, exact elsewhere, fast refused where its bound does not hold") {
  CHECK(FractionalLaw(5000, 0.1, 0.3).usesFastMemory(0.3));
  CHECK(FractionalLaw(5000, 0.1, 1.5).usesFastMemory(1.5));
  CHECK(FractionalLaw(5000, 0.1, -0.5).usesFastMemory(-0.5));
  CHECK_FALSE(FractionalLaw(5000, 0.1, -1.5).usesFastMemory(-1.5));
  CHECK_FALSE(FractionalLaw(5000, 0.1, 0.3, FractionalScheme::L1, FractionalMemoryChoice::Exact).usesFastMemory(0.3));
  CHECK_THROWS_AS(FractionalLaw(5000, 0.1, -1.5, FractionalScheme::L1, FractionalMemoryChoice::Fast), std::invalid_argument);
  // Exponents below 1e-7, where the kernel's bound fails (and 5e-324, where GSL aborted: fuzz/README.md,
  // finding 11), and a -> 0-, where 1 + a rounds to 1: the exact memory.
  CHECK(FractionalLaw::fastMemoryAllowed(0.0));  // elastic and viscous: no memory to keep
  CHECK(FractionalLaw::fastMemoryAllowed(1.0));
  CHECK_FALSE(FractionalLaw::fastMemoryAllowed(-1.5));
  CHECK(FastFractionalMemory::available(1e-7));
  CHECK(FastFractionalMemory::available(1 + 1e-7));
  for (double a : {5e-324, 1e-8, 1 + 1e-8, -1 + 1e-8, -5e-324}) {
    INFO("a = " << a);
    CHECK_FALSE(FastFractionalMemory::available(a));
    CHECK_FALSE(FractionalLaw::fastMemoryAllowed(a));
    CHECK_FALSE(FractionalLaw(5000, 0.1, a).usesFastMemory(a));
    CHECK_THROWS_AS(FractionalLaw(5000, 0.1, a, FractionalScheme::L1, FractionalMemoryChoice::Fast), std::invalid_argument);
  }
  // One kernel per exponent, shared by the collisions.
  const FractionalLaw law(5000, 0.1, 0.3);
  CHECK(law.kernelFor(0.3) == law.kernelFor(0.3));
  CHECK(law.kernelFor(0.3)->alpha() == 0.3);
  CHECK(FractionalLaw(5000, 0.1, 1.3).kernelFor(1.3)->alpha() == Approx(0.3));
  CHECK(FractionalLaw(5000, 0.1, -0.7).kernelFor(-0.7)->alpha() == Approx(0.3));
}

TEST_CASE("fast memory: the kernel is built for the law's horizon, within [10 delta, 100 s]") {
  using Choice = FractionalMemoryChoice;
  const FractionalLaw run(5000, 0.1, 0.3, FractionalScheme::L1, Choice::FastWhereAvailable, 2e-4);
  CHECK(run.horizon() == 2e-4);
  CHECK(run.kernelFor(0.3)->horizon() == 2e-4);
  // The kernel of [1e-7 s, 2e-4 s], shorter than the default's of [1e-7 s, 100 s] (25 and 59 exponentials).
  CHECK(run.kernelFor(0.3)->size() == SumOfExponentials(0.3, SumOfExponentials::defaultDelta, 2e-4).size());
  CHECK(run.kernelFor(0.3)->size() + 30 <= FractionalLaw(5000, 0.1, 0.3).kernelFor(0.3)->size());
  CHECK(FractionalLaw(5000, 0.1, 0.3, FractionalScheme::L1, Choice::FastWhereAvailable, 1e4).horizon() == FractionalLaw::longestHorizon);
  CHECK(FractionalLaw(5000, 0.1, 0.3, FractionalScheme::L1, Choice::FastWhereAvailable, 1e-9).horizon() ==
        10 * SumOfExponentials::defaultDelta);
  CHECK_THROWS_AS(FractionalLaw(5000, 0.1, 0.3, FractionalScheme::L1, Choice::FastWhereAvailable, 0.0), std::invalid_argument);
  // One kernel per alpha as computed: a = 0.5, 1.5 and -0.5 share one (alpha = 0.5 exactly); constants per a.
  const FractionalLaw rule(5000, 0.1, ConversionDegreeRule::constant(0.5));
  CHECK(rule.constantsFor(0.5) == rule.constantsFor(0.5));
  CHECK(rule.constantsFor(1.5)->kernel == rule.constantsFor(0.5)->kernel);
  CHECK(rule.constantsFor(-0.5)->kernel == rule.constantsFor(0.5)->kernel);
  CHECK(rule.constantsFor(1.5) != rule.constantsFor(0.5));
  CHECK(rule.constantsFor(-1.5) == nullptr);
}

TEST_CASE("fast memory: a collision's state says which bytes its force and commit read") {
  const NormalSample begin{0.0, 0.0, 1.0};
  const auto fast = FractionalLaw(5000, 0.1, 0.3, FractionalScheme::L1, FractionalMemoryChoice::Fast, 2e-4).begin(begin);
  // The state's header, the window and the 34 accumulators in use: more than 34 doubles, less than
  // all 72 the memory could hold.
  CHECK(fast->hotBytes() > 34 * sizeof(double));
  CHECK(fast->hotBytes() < FastFractionalMemory::maxExponentials * sizeof(double));
  CHECK(FractionalLaw(5000, 0.1, 0.3, FractionalScheme::L1, FractionalMemoryChoice::Exact).begin(begin)->hotBytes() == 0);
}
