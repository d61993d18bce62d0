#pragma once
// The fast memory (engine/laws/fractional/FastFractionalMemory.hpp) of collisions stepped at one fixed time step h,
// as the packing engine steps them: a collision begins at t_b anywhere inside a step, and from then
// on every point is committed at a step's end, h after the one before. Then the window holds the
// last two points and one interval is folded per step, so everything the fold and the history sum
// need depends on h alone: exp(-s_i h) and the interval integrals for one step, w_i exp(-2 s_i h)
// for the history at an age of two steps, h^p and (2h)^p for the window. They are computed once
// per law and step (this object), not per collision and step; only a collision's first interval
// (from t_b) is folded with factors of its own.
//
// A collision's state is a record of fixed size (recordBytes(): its points and accumulators) in
// storage the caller lays out: the packing engine keeps one per neighbour entry, in the order its
// sweep reads them, so that the sweep streams through them. advance() is the force and the commit
// in one call (one pass over the accumulators, in vector registers: fixedStep::SumAndFold): for
// engines that commit every point they evaluate, or drop the collision there (it ended).
//
// The results are FastFractionalMemory's for the same points to rounding: the step's factors are
// those of the nominal h, and so is the window's older interval (for 0 < a < 1 with the L1 scheme
// the newer one too), where FastFractionalMemory takes each interval's length as the clock's
// difference (the two differ by the rounding of t, 1e-16 relative per step at t = 1e-4 s).
#include "engine/laws/fractional/FastFractionalMemory.hpp"
#include "engine/laws/NormalLaw.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <new>
#include <vector>

namespace fracviz {

class StateWriter;
class StateReader;

namespace fixedStep {
// The accumulators come in blocks of this many lanes: a cache line, and whole vectors of every version.
constexpr std::size_t blockLanes = 8;
// advance()'s pass over the accumulators h at T, blockLanes blocks of them: returns the history sum
// at s, sum_i weight_i h_i, and folds [older, newer] into h: h_i = h_i decay_i + (constant flat_i -
// ramp sloped_i), with factors = weight, decay, flat, sloped, blockLanes blocks of each in a row.
using SumAndFold = double(double* h, const double* factors, std::size_t blocks, double constant, double ramp);
// The version for this processor (FixedStepMemory.cpp): eight lanes at a time with AVX-512, four
// with AVX2, two with x86-64's SSE2 (or another processor's vectors). Every version gives the same
// bits (the same arithmetic lane by lane, the lanes' sums added in one order): the pass does not make
// a result depend on the processor.
// flat: the version for ramp = 0 only (it ignores ramp), with the same bits as the other one there:
// the compact record's, whose density is flat (docs/performance.md, "The pass over the accumulators":
// 1.5 % fewer instructions on the dense scene).
SumAndFold* sumAndFoldHere(bool flat);
// Every version this processor can run, the portable one first and the one sumAndFoldHere() takes
// last (tests/test_fixed_step_memory.cpp).
std::vector<SumAndFold*> sumAndFoldVersions(bool flat);
}  // namespace fixedStep

class FixedStepMemory {
 public:
  // A collision's record: recordBytes() of storage, whole cache lines, that the caller lays out
  // (the packing engine: one per neighbour entry, 64-byte aligned). Record is only its handle; the
  // layout is this class's, one of two:
  // - in general, a header line (Header: the window's two points, t_b and a count), then the kernel's
  //   exponentials() accumulators and zeros up to whole blocks of fixedStep::blockLanes;
  // - for 0 < a < 1 with the L1 scheme (compact(): the default, and the dense scene's law), lanes
  //   only: the accumulators and zeros, and in the last three lanes the newer point's overlap, the
  //   older point's and the count. The slopes of eq45 need nothing else from the third point on,
  //   and the header line would make four lines of the three that 21 accumulators take (1000-step
  //   scenes). Until the first interval is folded the accumulators are 0, and lanes 0 and 1 hold t_b
  //   and the newer point's time. The last block's factors pass the three lanes through the pass
  //   unchanged (weight 0, decay 1).
  struct Record;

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
  std::size_t exponentials() const { return constants_->kernel->size(); }
  bool compact() const { return derivativeL1_; }
  // A record's lanes of doubles that the accumulators' pass runs over: exponentials() accumulators,
  // zeros, and in the compact layout the three of its points and count.
  std::size_t lanes() const { return fixedStep::blockLanes * blocks_; }
  // A record: 8 lanes() bytes, plus the header line unless compact(): whole cache lines (192 bytes,
  // compact, at 21 exponentials; 256 in general).
  std::size_t recordBytes() const { return (compact() ? 0 : sizeof(Header)) + lanes() * sizeof(double); }
  // Points committed so far, t_b included.
  std::uint64_t committed(const Record& r) const;

  // A new collision at its begin point (as FastFractionalMemory's constructor): writes the whole record.
  void begin(Record& r, const NormalSample& atBegin) const;
  // The operator at s (as FastFractionalMemory::evaluate), and s committed (append). s must be the
  // collision's first point after t_b, or a step after the last one (oneStepAfter): else std::logic_error,
  // but the compact record keeps no times after its second point, and from its third on takes every
  // point as a step after the last (the packing engine advances each collision at every step's end).
  // Always inlined: GCC 12 kept it out of line in the packing engine's sweep.
  [[gnu::always_inline]] double advance(Record& r, const NormalSample& s, const StepSpan& span) const;

  // Checkpoints: the record's points, count and accumulators, bit for bit (in one format for both
  // layouts; what the compact record does not keep is written as NaN).
  void save(const Record& r, StateWriter& out) const;
  void restore(Record& r, StateReader& in) const;

 private:
  // The general layout's first line.
  struct Header {
    double tb = 0, rateAtBegin = 0;  // the begin, and eq32's initial term (1 < a < 2)
    NormalSample newer;              // the last point committed
    // The window's older point, at T, the accumulators' time: t_b while committed <= 2, then a step
    // before newer (every point is a step after the last, to 1e-6 of it: oneStepAfter), so its time
    // is not kept (points()).
    double olderOverlap = 0, olderRate = 0;
    std::uint64_t committed = 0;     // points committed, t_b included
  };
  // A record's points and count in either layout, as advanceFirst(), save() and restore() use them.
  struct Points {
    double tb = 0, rateAtBegin = 0;
    NormalSample older, newer;
    std::uint64_t committed = 0;
  };
  Points points(const Record& r) const;
  void setPoints(Record& r, const Points& p) const;  // the compact record's times only while committed < 3

  static Header& header(Record& r) { return *std::launder(reinterpret_cast<Header*>(&r)); }
  static const Header& header(const Record& r) { return *std::launder(reinterpret_cast<const Header*>(&r)); }
  // The lanes: after the header line, or from the record's start (compact).
  double* lanes(Record& r) const {
    return compact() ? reinterpret_cast<double*>(&r) : reinterpret_cast<double*>(&header(r) + 1);
  }
  const double* lanes(const Record& r) const {
    return compact() ? reinterpret_cast<const double*>(&r) : reinterpret_cast<const double*>(&header(r) + 1);
  }
  // The compact record's last three lanes.
  std::size_t newerLane() const { return lanes() - 3; }
  std::size_t olderLane() const { return lanes() - 2; }
  std::size_t countLane() const { return lanes() - 1; }
  // The lanes before them (all of them in general): the accumulators and their zeros.
  std::size_t accumulatorLanes() const { return compact() ? lanes() - 3 : lanes(); }

  // One step after the last point, to 1e-6 of the step plus the clock's rounding at s.t.
  bool oneStepAfter(double last, const NormalSample& s) const {
    return std::abs((s.t - last) - step_) <= 1e-6 * step_ + 8 * std::numeric_limits<double>::epsilon() * std::abs(s.t);
  }
  [[noreturn]] void notOneStep(double last, const NormalSample& s) const;
  double advanceFirst(Record& r, const NormalSample& s, const StepSpan& span) const;  // the first two points after t_b
  // advance() from the third point for 0 < a < 1 with the L1 scheme (the compact record's lanes);
  // always inlined, as advance().
  [[gnu::always_inline]] double advanceDerivativeL1(double* x, const NormalSample& s) const;
  // The first interval [t_b, t_1] into the accumulators, with factors of its own length.
  void foldFirst(Record& r, const NormalSample& before, const NormalSample& newer) const;

  std::shared_ptr<const FastFractionalMemory::Constants> constants_;
  double step_;
  double oneStepPower_, twoStepPower_;        // h^p, (2h)^p
  double inverseStep_;                        // 1 / h
  bool derivativeL1_;                         // 0 < a < 1 with the L1 scheme: the compact record, advanceDerivativeL1
  fixedStep::SumAndFold* sumAndFold_;  // the flat one for the compact record (advanceDerivativeL1 passes ramp 0)
  std::size_t blocks_;  // of lanes, enough for exponentials() (and the compact record's three)
  // sumAndFold_'s, lanes() of each: w_i exp(-2 s_i h) (the weight for the history at an
  // age of two steps), then exp(-s_i h), decayIntegral(s_i, h), rampIntegral(s_i, h); zeros in the
  // lanes past the kernel's, so that their accumulators stay 0, except the decay of the compact
  // record's last three lanes: 1, so that they pass through unchanged.
  std::vector<double> factors_;
};

// Inline: the packing engine's sweep calls it for every collision at every step.
inline double FixedStepMemory::advance(Record& r, const NormalSample& s, const StepSpan& span) const {
  if (derivativeL1_) {
    double* x = lanes(r);
    if (x[countLane()] < 3) return advanceFirst(r, s, span);
    return advanceDerivativeL1(x, s);
  }
  Header& head = header(r);
  if (head.committed < 3) return advanceFirst(r, s, span);
  if (!oneStepAfter(head.newer.t, s)) notOneStep(head.newer.t, s);
  const FastFractionalMemory::Constants& k = *constants_;
  // The window's two intervals, [older, newer] and [newer, s], a step each.
  const NormalSample before{head.newer.t - step_, head.olderOverlap, head.olderRate};
  const double window = k.windowTerm(before, head.newer, s.t, twoStepPower_, oneStepPower_) +
                        k.windowTerm(head.newer, s, s.t, oneStepPower_, 0.0);
  // The history at s (age two steps from T), then the fold of [older, newer], in one pass.
  const FastFractionalMemory::Constants::Density g = k.density(before, head.newer);
  const double history = sumAndFold_(lanes(r), factors_.data(), blocks_, g.constant, g.ramp);
  head.olderOverlap = head.newer.overlap;  // s committed: newer becomes the older point
  head.olderRate = head.newer.rate;
  head.newer = s;
  ++head.committed;
  return k.value(window, history, head.tb, head.rateAtBegin, span, s.t);
}

// 0 < a < 1 with the L1 scheme, the default, on the compact record's lanes x: advance()'s
// windowTerm, density and value written out for two intervals of one step each, the slopes by the
// step's reciprocal: no division and no switch on the range, 8 % fewer instructions per
// particle-step on the dense scene of 8,000 spheres (docs/performance.md, "The pass over the
// accumulators").
inline double FixedStepMemory::advanceDerivativeL1(double* x, const NormalSample& s) const {
  const FastFractionalMemory::Constants& k = *constants_;
  const double newer = x[newerLane()];
  const double olderSlope = (newer - x[olderLane()]) * inverseStep_;  // A on [older, newer]
  const double newerSlope = (s.overlap - newer) * inverseStep_;       // A on [newer, s]
  // eq45 (n = 1) on the window: A [(s.t - t_{l-1})^p - (s.t - t_l)^p] per interval.
  const double window = olderSlope * (twoStepPower_ - oneStepPower_) + newerSlope * oneStepPower_;
  const double history = sumAndFold_(x, factors_.data(), blocks_, olderSlope, 0.0);  // the last three lanes unchanged
  x[olderLane()] = newer;  // s committed: newer becomes the older point
  x[newerLane()] = s.overlap;
  x[countLane()] += 1;
  return window * k.invGamma1 + history * k.invGammaHistory;
}

}  // namespace fracviz
