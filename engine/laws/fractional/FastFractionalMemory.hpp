#pragma once
// The memory of the fractional operator (eq32-eq34) in constant time per step: the fast L1 idea of
// Jiang, Zhang, Zhang, Zhang, Commun. Comput. Phys. 21 (2017) 650, on non-uniform steps.
//   history = local window (exact, FractionalIntervals.hpp) + older intervals (sum of exponentials).
// The window holds the committed points of the last `delta` (the kernel's lower bound): an interval
// leaves it once it ended at least delta before the newest point, so every interval in the
// accumulated part is at least delta old at any trial time and the kernel's bound holds for it.
// The older part is one accumulator per exponential, H_i = int g(tau) exp(-s_i (T - tau)) dtau over
// [t_b, T] (T the window's start), advanced exactly when an interval leaves the window; g is the
// interval's zeta' (0 < a < 1), zeta'' (1 < a < 2) or zeta (-1 < a < 0), piecewise constant or
// linear as in the exact sums. Same interface and same results as FractionalMemory to the kernel's
// relative error (SumOfExponentials::bound) times the sum of the history's absolute terms.
// Fixed size, held inline (no allocation of its own): the scalars, windowCapacity points, then
// maxExponentials accumulators of which the kernel's size() are used; hotEnd() is where the part
// that force and commit read ends (docs/numerics.md, "Fast memory").
#include "engine/laws/fractional/FractionalIntervals.hpp"
#include "engine/laws/NormalLaw.hpp"
#include "engine/laws/fractional/SumOfExponentials.hpp"

#include <array>
#include <cstdint>
#include <memory>

namespace fracviz {

class StateWriter;
class StateReader;

class FastFractionalMemory {
 public:
  // The window's capacity in points. More points within delta of the newest one (more than
  // windowCapacity - 1 commits in 1e-7 s) fold the oldest interval early: the bound then fails for the
  // trial points within delta of that interval's end (counted by earlyFolds()).
  static constexpr std::size_t windowCapacity = 6;
  // The most exponentials a kernel may have: SumOfExponentials has 67 at its longest range (1e9).
  static constexpr std::size_t maxExponentials = 72;

  // The conversion degrees with a completely monotone kernel t^(-alpha), 0 < alpha < 1:
  // 0 < a < 1 (alpha = a), 1 < a < 2 (alpha = a - 1, on zeta''), -1 < a < 0 (alpha = 1 + a, the
  // integral of order -a), taken where alpha >= smallestExponent (and alpha < 1 as computed).
  // Elsewhere (-2 < a <= -1, and a within 1e-7 above 0, 1 or -1) only the exact memory.
  static bool available(double order);
  // The smallest kernel exponent taken (the kernel's error there: 7e-16). The kernel holds below it
  // too (2.4e-15 at 1e-8, 1.3e-15 at 1e-12), but Gamma(alpha) overflows as alpha -> 5e-324
  // (fuzz/README.md, finding 11), and the rule for scenes stays as it was.
  static constexpr double smallestExponent = 1e-7;
  static double kernelExponent(double order);  // alpha

  // What every collision of one conversion degree shares: the kernel and the constants of eq45/eq46,
  // built once (FractionalLaw::kernelFor, constantsFor) so that a collision holds one pointer to them.
  struct Constants {
    // kernel: SumOfExponentials(kernelExponent(order)) (any delta and horizon).
    Constants(double order, FractionalScheme scheme, std::shared_ptr<const SumOfExponentials> kernel);
    enum class Range { BelowOne, AboveOne, Integral };
    double a;
    Range range;
    FractionalScheme scheme;
    double p;                       // n - a (derivative) or beta = -a (integral)
    double invGamma1, invGamma2;    // as FractionalMemory
    double invGammaHistory;         // 1/Gamma(1 - alpha): turns int g(tau) (t - tau)^-alpha into the operator
    std::shared_ptr<const SumOfExponentials> kernel;

    // The memory's formulas, shared with engine/laws/fractional/FixedStepMemory.hpp. g on an interval [from, to]
    // as it is folded: g(tau) = constant - ramp (to.t - tau), zeta' (0 < a < 1), zeta'' (1 < a < 2)
    // or zeta (-1 < a < 0), constant (A_l of eq45; B_l of eq46, paper) or linear (eq46, L1).
    struct Density {
      double constant = 0, ramp = 0;
    };
    Density density(const NormalSample& from, const NormalSample& to) const;
    // One window interval's exact term at the trial time t (to.t > from.t), given (t - from.t)^p and (t - to.t)^p.
    double windowTerm(const NormalSample& from, const NormalSample& to, double t, double atFrom, double atTo) const;
    // The operator (eq45, eq46; eq32's initial term for 1 < a < 2) from the window's terms and the
    // history sum int g(tau) (t - tau)^-alpha dtau over what was folded.
    double value(double window, double history, double tb, double rateAtBegin, const StepSpan& span, double t) const;
  };

  FastFractionalMemory(std::shared_ptr<const Constants> constants, const NormalSample& atBegin);
  FastFractionalMemory(double order, FractionalScheme scheme, const NormalSample& atBegin,
                       std::shared_ptr<const SumOfExponentials> kernel);

  void append(const NormalSample& s);
  // As FractionalMemory::evaluate.
  double evaluate(const NormalSample& s, const StepSpan& span) const;

  std::size_t size() const { return committed_; }  // committed points, as FractionalMemory::size()
  std::size_t windowSize() const { return count_; }
  std::uintmax_t earlyFolds() const { return earlyFolds_; }
  // Just past the last accumulator in use: from the object's start to here is what evaluate() and
  // append() read (the packing engine prefetches it).
  const void* hotEnd() const { return accumulator_.data() + exponentials_; }

  // Checkpoints: the whole fixed-size state (window, accumulators, counters), bit for bit.
  void save(StateWriter& out) const;
  void restore(StateReader& in);
  // One window point (t, zeta, zeta') in a checkpoint, as this memory and FixedStepMemory write it.
  static void saveSample(StateWriter& out, const NormalSample& p);
  static NormalSample restoreSample(StateReader& in);

 private:
  void fold();  // the window's oldest interval -> the accumulators
  double history(double t) const;  // sum_i w_i exp(-s_i (t - T)) H_i

  // What the hot path reads, in this order; windowCapacity is small so that the accumulators follow
  // the few points in use closely (hotEnd()).
  std::shared_ptr<const Constants> constants_;
  std::uint32_t count_ = 0;
  std::uint32_t exponentials_ = 0;  // constants_->kernel->size()
  std::size_t committed_ = 0;
  std::uintmax_t earlyFolds_ = 0;
  double tb_, rateAtBegin_;         // the initial term (1 < a < 2)
  std::array<NormalSample, windowCapacity> window_{};  // window_[0].t = T, the accumulators' time
  std::array<double, maxExponentials> accumulator_{};  // H_i, the first exponentials_ in use
};

// Inline: the fixed-step memory calls them a few times per step of every collision.
inline FastFractionalMemory::Constants::Density FastFractionalMemory::Constants::density(const NormalSample& from,
                                                                              const NormalSample& to) const {
  switch (range) {
    case Range::BelowOne: return {interval::slope(from, to, scheme), 0.0};
    case Range::AboveOne: return {interval::curvature(from, to), 0.0};
    case Range::Integral:
      return {to.overlap, scheme == FractionalScheme::L1 ? (to.overlap - from.overlap) / (to.t - from.t) : 0.0};
  }
  return {};
}

inline double FastFractionalMemory::Constants::windowTerm(const NormalSample& from, const NormalSample& to, double t,
                                                   double atFrom, double atTo) const {
  switch (range) {
    case Range::BelowOne: return interval::derivativeTerm(interval::slope(from, to, scheme), atFrom, atTo);
    case Range::AboveOne: return interval::derivativeTerm(interval::curvature(from, to), atFrom, atTo);
    case Range::Integral: return interval::integralTerm(from, to, t, atFrom, atTo, p, scheme, invGamma1, invGamma2);
  }
  return 0.0;
}

inline double FastFractionalMemory::Constants::value(double window, double history, double tb, double rateAtBegin,
                                              const StepSpan& span, double t) const {
  const double older = history * invGammaHistory;
  switch (range) {
    case Range::BelowOne: return window * invGamma1 + older;  // eq45, n = 1
    case Range::AboveOne:                                      // eq45, n = 2, + eq32's initial term
      return rateAtBegin * interval::initialKernel(tb, span, t, a, invGamma1, invGamma2) + (window * invGamma1 + older);
    case Range::Integral: return window + older;  // eq46
  }
  return 0.0;
}

}  // namespace fracviz
