#pragma once
// The fast memory (engine/FastFractionalMemory.hpp) of collisions stepped at one fixed time step h,
// as the packing engine steps them: a collision begins at t_b anywhere inside a step, and from then
// on every point is committed at a step's end, h after the one before.
//
// Every other step folds: the engine's even steps (folds()) fold the window's two older intervals
// into the accumulators, sum the history for that step and precompute it for the next one; the odd
// steps read that sum and add an interval to the window. So a step that does not fold reads and
// writes one cache line of a collision's record (0 < a < 1, and the integral with the paper's
// scheme; two for 1 < a < 2 and the L1 integral, hotLines()), and the accumulators are touched
// every other step: the packing engine's sweep waits for cache lines, not arithmetic (bench/README.md).
// Everything the fold and the window need depends on h alone: exp(-2 s_i h), the interval
// integrals for one step, w_i exp(-2 s_i h) and w_i exp(-3 s_i h) for the history at ages of two
// and three steps, each window interval's term at ages 0-1, 1-2 and 2-3 steps. They are computed
// once per law and step (this object), not per collision and step; only a collision's first
// interval (from t_b) has factors of its own.
//
// A collision's state is a Record of fixed size (recordBytes(): its accumulators follow it) in
// storage the caller lays out: the packing engine keeps one per neighbour entry, in the order its
// sweep reads them, so that the sweep streams through them. advance() is the force and the commit
// in one call: for engines that commit every point they evaluate, or drop the collision there (it
// ended).
//
// The results are FastFractionalMemory's for the same points to the kernel's bound: both fold an
// interval only once it is two steps old, and this memory's factors are those of the nominal h,
// where FastFractionalMemory takes each interval's length as the clock's difference.
#include "engine/FastFractionalMemory.hpp"
#include "engine/NormalLaw.hpp"

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace fracviz {

class StateWriter;
class StateReader;

class FixedStepMemory {
 public:
  // A collision's state, followed in its storage by the kernel's size() accumulators, at the time T
  // of the window's start. The window holds the intervals from T to newer, a step each, oldest
  // first: two after a step that did not fold, one after a step that folded. Its first interval
  // [t_b, t_1] is shorter, and it sits in the window until the first step that folds after t_1.
  struct Record {
    // The first cache line: all that a step which does not fold reads and writes, for 0 < a < 1
    // and the integral with the paper's scheme.
    NormalSample newer;              // the last committed point
    double density[2] = {0, 0};      // the window's intervals: Density::constant, oldest first
    double nextHistory = 0;          // after a step that folded, the history at the next step; else NaN
    std::uint64_t committed = 0;     // points committed, t_b included
    double tb = 0;                   // the begin
    // The second: eq32's initial term (1 < a < 2) and the L1 integral's ramps.
    double rateAtBegin = 0;
    double ramp[2] = {0, 0};         // Density::ramp of the window's intervals
  };

  // The memory of a law's collisions (its constants: FractionalLaw::constantsFor) at `step`. Its
  // kernel is the law's for ages from two steps (the youngest age it is summed at) to the law's
  // horizon, so it has fewer exponentials than the law's (whose delta is below the step).
  // Throws std::invalid_argument unless fits(law, step).
  FixedStepMemory(const FastFractionalMemory::Constants& law, double step);
  // Whether a law's collisions can be stepped at `step`: FastFractionalMemory folds an interval one
  // step after its end only if its kernel's delta does not exceed the step, and the horizon must be
  // beyond two steps.
  static bool fits(const FastFractionalMemory::Constants& law, double step);
  // Whether the engine's step number `step` (its count since the start) folds: the even ones.
  static bool folds(std::uint64_t step) { return step % 2 == 0; }

  // The law's, with the kernel for [2 step, horizon].
  const FastFractionalMemory::Constants& constants() const { return *constants_; }
  double step() const { return step_; }
  std::size_t exponentials() const { return decay_.size(); }
  // A record and its accumulators, rounded up to whole cache lines (64 bytes).
  std::size_t recordBytes() const { return recordBytes_; }
  // The cache lines at the record's start that a step which does not fold reads and writes.
  std::size_t hotLines() const { return hotLines_; }

  // A new collision at its begin point (as FastFractionalMemory's constructor): writes the whole record.
  void begin(Record& r, const NormalSample& atBegin) const;
  // The operator at s (as FastFractionalMemory::evaluate), and s committed (append); `folding`:
  // folds(the step s ends). s must be the collision's first point after t_b, or a step after the
  // last one (oneStepAfter), and steps must alternate between folding and not: else std::logic_error.
  double advance(Record& r, const NormalSample& s, const StepSpan& span, bool folding) const;

  // Checkpoints: the record and its accumulators, bit for bit.
  void save(const Record& r, StateWriter& out) const;
  void restore(Record& r, StateReader& in) const;

 private:
  using Density = FastFractionalMemory::Constants::Density;
  // One step after the last point, to 1e-6 of the step plus the clock's rounding at s.t.
  bool oneStepAfter(const Record& r, const NormalSample& s) const {
    return std::abs((s.t - r.newer.t) - step_) <= 1e-6 * step_ + 8 * std::numeric_limits<double>::epsilon() * std::abs(s.t);
  }
  // The step before this one folded if and only if this one does not.
  static bool alternates(const Record& r, bool folding) { return std::isnan(r.nextHistory) == folding; }
  [[noreturn]] void notOneStep(const Record& r, const NormalSample& s) const;
  [[noreturn]] static void notAlternating(bool folding);
  // The points up to the first step that folds after t_1, when the first interval is in the window.
  double advanceFirst(Record& r, const NormalSample& s, const StepSpan& span, bool folding) const;
  // A window interval's term when it spans the ages k to k + 1 steps at the trial time.
  double windowTerm(double constant, double ramp, std::size_t k) const {
    return constant * constantTerm_[k] + ramp * rampTerm_[k];
  }
  double value(const Record& r, double window, double history, const StepSpan& span, double t) const {
    return aboveOne_ ? constants_->value(window, history, r.tb, r.rateAtBegin, span, t)
                     : constants_->value(window, history, 0.0, 0.0, span, t);
  }
  // The window's two intervals (oldest first, ending a step after T and at T + 2 steps) folded into
  // the accumulators: returns the history three steps after the old T and sets the next step's (two
  // steps after the new T).
  double foldWindow(Record& r, Density first, Density second) const;
  static double* accumulators(Record& r) { return reinterpret_cast<double*>(&r + 1); }
  static const double* accumulators(const Record& r) { return reinterpret_cast<const double*>(&r + 1); }

  std::shared_ptr<const FastFractionalMemory::Constants> constants_;
  double step_;
  std::size_t recordBytes_, hotLines_;
  bool aboveOne_, ramps_;                                   // 1 < a < 2; the L1 integral
  std::array<double, 3> stepPower_;                         // (k h)^p, k = 1, 2, 3
  std::array<double, 3> constantTerm_{}, rampTerm_{};       // windowTerm at the ages k..k+1 steps
  std::vector<double> decay_, flat_, sloped_;               // exp(-s_i h), decayIntegral(s_i, h), rampIntegral(s_i, h)
  std::vector<double> twoStepDecay_, olderFlat_, olderSloped_;  // exp(-2 s_i h); flat_, sloped_ times exp(-s_i h)
  std::vector<double> twoStepWeight_, threeStepWeight_;     // w_i exp(-2 s_i h), w_i exp(-3 s_i h)
};

// Inline: the packing engine's sweep calls it for every collision at every step.
inline double FixedStepMemory::advance(Record& r, const NormalSample& s, const StepSpan& span, bool folding) const {
  if (r.committed < 4 && (r.committed < 3 || folding)) [[unlikely]]
    return advanceFirst(r, s, span, folding);
  if (!oneStepAfter(r, s)) notOneStep(r, s);
  if (!alternates(r, folding)) notAlternating(folding);
  const Density g = constants_->density(r.newer, s);  // the newest interval, [newer, s]
  double window = windowTerm(g.constant, g.ramp, 0), history;
  if (folding) {
    const Density older{r.density[0], ramps_ ? r.ramp[0] : 0.0}, younger{r.density[1], ramps_ ? r.ramp[1] : 0.0};
    window += windowTerm(older.constant, older.ramp, 2) + windowTerm(younger.constant, younger.ramp, 1);
    history = foldWindow(r, older, younger);
    r.density[0] = g.constant;
    if (ramps_) r.ramp[0] = g.ramp;
  } else {
    window += windowTerm(r.density[0], ramps_ ? r.ramp[0] : 0.0, 1);
    history = r.nextHistory;
    r.nextHistory = std::numeric_limits<double>::quiet_NaN();
    r.density[1] = g.constant;
    if (ramps_) r.ramp[1] = g.ramp;
  }
  r.newer = s;
  ++r.committed;
  return value(r, window, history, span, s.t);
}

inline double FixedStepMemory::foldWindow(Record& r, Density first, Density second) const {
  const auto n = static_cast<Eigen::Index>(decay_.size());
  Eigen::Map<Eigen::ArrayXd> h(accumulators(r), n);
  const Eigen::Map<const Eigen::ArrayXd> decay(twoStepDecay_.data(), n), flat(flat_.data(), n),
      olderFlat(olderFlat_.data(), n), threeSteps(threeStepWeight_.data(), n), twoSteps(twoStepWeight_.data(), n);
  const double history = (threeSteps * h).sum();
  if (first.ramp == 0 && second.ramp == 0) {
    h = h * decay + (first.constant * olderFlat + second.constant * flat);
  } else {
    const Eigen::Map<const Eigen::ArrayXd> sloped(sloped_.data(), n), olderSloped(olderSloped_.data(), n);
    h = h * decay + (first.constant * olderFlat + second.constant * flat) - (first.ramp * olderSloped + second.ramp * sloped);
  }
  r.nextHistory = (twoSteps * h).sum();
  return history;
}

}  // namespace fracviz
