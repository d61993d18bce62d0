#pragma once
// The fast memory (engine/FastFractionalMemory.hpp) of collisions stepped at one fixed time step h,
// as the packing engine steps them: a collision begins at t_b anywhere inside a step, and from then
// on every point is committed at a step's end, h after the one before. Then the window holds the
// last two points and one interval is folded per step, so everything the fold and the history sum
// need depends on h alone: exp(-s_i h) and the interval integrals for one step, w_i exp(-2 s_i h)
// for the history at an age of two steps, h^p and (2h)^p for the window. They are computed once
// per law and step (this object), not per collision and step; only a collision's first interval
// (from t_b) is folded with factors of its own.
//
// A collision's state is a Record of fixed size (recordBytes(): its accumulators follow it) in
// storage the caller lays out: the packing engine keeps one per neighbour entry, in the order its
// sweep reads them, so that the sweep streams through them. advance() is the force and the commit
// in one call (two passes over the accumulators, which stay in the first-level cache between them):
// for engines that commit every point they evaluate, or drop the collision there (it ended).
//
// The results are FastFractionalMemory's for the same points to rounding: the step's factors are
// those of the nominal h, where FastFractionalMemory takes each interval's length as the clock's
// difference (the two differ by the rounding of t, 1e-16 relative per step at t = 1e-4 s).
#include "engine/FastFractionalMemory.hpp"
#include "engine/NormalLaw.hpp"

#include <Eigen/Core>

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
  // A collision's state, followed in its storage by the kernel's size() accumulators.
  struct Record {
    double tb = 0, rateAtBegin = 0;  // the begin, and eq32's initial term (1 < a < 2)
    NormalSample older, newer;       // the window: older.t = T, the accumulators' time; newer, the last committed
    std::uint64_t committed = 0;     // points committed, t_b included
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

  // The law's, with the kernel for [2 step, horizon].
  const FastFractionalMemory::Constants& constants() const { return *constants_; }
  double step() const { return step_; }
  std::size_t exponentials() const { return decay_.size(); }
  // A record and its accumulators, rounded up to whole cache lines (64 bytes).
  std::size_t recordBytes() const { return recordBytes_; }

  // A new collision at its begin point (as FastFractionalMemory's constructor): writes the whole record.
  void begin(Record& r, const NormalSample& atBegin) const;
  // The operator at s (as FastFractionalMemory::evaluate), and s committed (append). s must be the
  // collision's first point after t_b, or a step after the last one (oneStepAfter): else std::logic_error.
  double advance(Record& r, const NormalSample& s, const StepSpan& span) const;

  // Checkpoints: the record and its accumulators, bit for bit.
  void save(const Record& r, StateWriter& out) const;
  void restore(Record& r, StateReader& in) const;

 private:
  // One step after the last point, to 1e-6 of the step plus the clock's rounding at s.t.
  bool oneStepAfter(const Record& r, const NormalSample& s) const {
    return std::abs((s.t - r.newer.t) - step_) <= 1e-6 * step_ + 8 * std::numeric_limits<double>::epsilon() * std::abs(s.t);
  }
  [[noreturn]] void notOneStep(const Record& r, const NormalSample& s) const;
  double advanceFirst(Record& r, const NormalSample& s, const StepSpan& span) const;  // the first two points after t_b
  static double* accumulators(Record& r) { return reinterpret_cast<double*>(&r + 1); }
  static const double* accumulators(const Record& r) { return reinterpret_cast<const double*>(&r + 1); }
  void foldFirst(Record& r) const;  // the first interval [t_b, t_1], with factors of its own length

  std::shared_ptr<const FastFractionalMemory::Constants> constants_;
  double step_;
  std::size_t recordBytes_;
  double oneStepPower_, twoStepPower_;        // h^p, (2h)^p
  std::vector<double> decay_, flat_, sloped_;  // exp(-s_i h), decayIntegral(s_i, h), rampIntegral(s_i, h)
  std::vector<double> twoStepWeight_;          // w_i exp(-2 s_i h)
};

// Inline: the packing engine's sweep calls it for every collision at every step.
inline double FixedStepMemory::advance(Record& r, const NormalSample& s, const StepSpan& span) const {
  if (r.committed < 3) return advanceFirst(r, s, span);
  if (!oneStepAfter(r, s)) notOneStep(r, s);
  const FastFractionalMemory::Constants& k = *constants_;
  // The window's two intervals, [older, newer] and [newer, s], a step each.
  const double window = k.windowTerm(r.older, r.newer, s.t, twoStepPower_, oneStepPower_) +
                        k.windowTerm(r.newer, s, s.t, oneStepPower_, 0.0);
  // The history at s (age two steps from T), then the fold of [older, newer]: the accumulators
  // stay in the first-level cache between the two passes.
  const FastFractionalMemory::Constants::Density g = k.density(r.older, r.newer);
  const auto n = static_cast<Eigen::Index>(decay_.size());
  Eigen::Map<Eigen::ArrayXd> h(accumulators(r), n);
  const Eigen::Map<const Eigen::ArrayXd> decay(decay_.data(), n), flat(flat_.data(), n), sloped(sloped_.data(), n),
      weight(twoStepWeight_.data(), n);
  const double history = (weight * h).sum();
  if (g.ramp == 0)
    h = h * decay + g.constant * flat;
  else
    h = h * decay + (g.constant * flat - g.ramp * sloped);
  r.older = r.newer;
  r.newer = s;
  ++r.committed;
  return k.value(window, history, r.tb, r.rateAtBegin, span, s.t);
}

}  // namespace fracviz
