#include "engine/laws/fractional/FixedStepMemory.hpp"
#include "engine/laws/fractional/ExponentialIntervals.hpp"
#include "engine/core/StateArchive.hpp"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace fracviz {

namespace {
// advance()'s pass over the accumulators (fixedStep::SumAndFold), a block of eight lanes at a time
// in GCC's vector extension: as Eigen expressions it was a third of the fractional sweep's
// instructions, two passes of 2 lanes with their size and alias checks (docs/performance.md,
// "The pass over the accumulators"). One source for every instruction set: compiled for AVX-512 a
// block is one Vector of eight lanes, for AVX2 two of four, for SSE2 four of two, and each lane's
// arithmetic is the same, since the engine never contracts a * b + c into one rounding
// (engine/CMakeLists.txt); the eight lanes' sums are then added in one order for every width. So
// every version gives the same bits. Inlined into each processor's version below, twice: for any
// density, and (ramped = false) for a flat one, ramp 0, that skips the ramp's factors.
typedef double TwoLanes __attribute__((vector_size(2 * sizeof(double))));
typedef double FourLanes __attribute__((vector_size(4 * sizeof(double))));
typedef double EightLanes __attribute__((vector_size(8 * sizeof(double))));
static_assert(fixedStep::blockLanes == 8, "a block is eight lanes");

// The total of q = (l0 + l4, l1 + l5, l2 + l6, l3 + l7) as ((l0 + l4) + (l2 + l6)) + ((l1 + l5) + (l3 + l7)).
[[gnu::always_inline]] inline double pairedTotal(FourLanes q) {
  const TwoLanes r = __builtin_shufflevector(q, q, 0, 1) + __builtin_shufflevector(q, q, 2, 3);
  return r[0] + r[1];
}

// sum[p] holds lanes p * width .. p * width + width - 1 of the eight: their total as
// ((l0 + l4) + (l2 + l6)) + ((l1 + l5) + (l3 + l7)), for every width.
template <class Vector>
[[gnu::always_inline]] inline double laneTotal(const Vector* sum) {
  if constexpr (sizeof(Vector) == sizeof(EightLanes)) {
    return pairedTotal(__builtin_shufflevector(sum[0], sum[0], 0, 1, 2, 3) + __builtin_shufflevector(sum[0], sum[0], 4, 5, 6, 7));
  } else if constexpr (sizeof(Vector) == sizeof(FourLanes)) {
    return pairedTotal(sum[0] + sum[1]);
  } else {
    static_assert(sizeof(Vector) == sizeof(TwoLanes));
    const TwoLanes r = (sum[0] + sum[2]) + (sum[1] + sum[3]);
    return r[0] + r[1];
  }
}

template <class Vector, bool ramped>
[[gnu::always_inline]] inline double sumAndFoldBy(double* h, const double* factors, std::size_t blocks, double constant,
                                                  double ramp) {
  constexpr std::size_t width = sizeof(Vector) / sizeof(double), parts = fixedStep::blockLanes / width;
  const std::size_t n = fixedStep::blockLanes * blocks;
  const double *weight = factors, *decay = factors + n, *flat = factors + 2 * n, *sloped = factors + 3 * n;
  Vector sum[parts] = {};
  for (std::size_t block = 0; block < n; block += fixedStep::blockLanes) {
    for (std::size_t p = 0; p < parts; ++p) {
      const std::size_t i = block + p * width;
      Vector before, w, d, f;
      std::memcpy(&before, h + i, sizeof(Vector));
      std::memcpy(&w, weight + i, sizeof(Vector));
      std::memcpy(&d, decay + i, sizeof(Vector));
      std::memcpy(&f, flat + i, sizeof(Vector));
      sum[p] += w * before;
      Vector source = constant * f;
      if (ramped && ramp != 0) {
        Vector r;
        std::memcpy(&r, sloped + i, sizeof(Vector));
        source -= ramp * r;
      }
      const Vector after = before * d + source;
      std::memcpy(h + i, &after, sizeof(Vector));
    }
  }
  return laneTotal(sum);
}

template <bool ramped>
double sumAndFoldSse2(double* h, const double* factors, std::size_t blocks, double constant, double ramp) {
  return sumAndFoldBy<TwoLanes, ramped>(h, factors, blocks, constant, ramp);
}
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
template <bool ramped>
[[gnu::target("avx2")]] double sumAndFoldAvx2(double* h, const double* factors, std::size_t blocks, double constant,
                                              double ramp) {
  return sumAndFoldBy<FourLanes, ramped>(h, factors, blocks, constant, ramp);
}
template <bool ramped>
[[gnu::target("avx512f")]] double sumAndFoldAvx512(double* h, const double* factors, std::size_t blocks, double constant,
                                                   double ramp) {
  return sumAndFoldBy<EightLanes, ramped>(h, factors, blocks, constant, ramp);
}
#endif
}  // namespace

std::vector<fixedStep::SumAndFold*> fixedStep::sumAndFoldVersions(bool flat) {
  std::vector<SumAndFold*> versions{flat ? sumAndFoldSse2<false> : sumAndFoldSse2<true>};
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
  if (__builtin_cpu_supports("avx2")) versions.push_back(flat ? sumAndFoldAvx2<false> : sumAndFoldAvx2<true>);
  if (__builtin_cpu_supports("avx512f")) versions.push_back(flat ? sumAndFoldAvx512<false> : sumAndFoldAvx512<true>);
#endif
  return versions;
}

fixedStep::SumAndFold* fixedStep::sumAndFoldHere(bool flat) { return sumAndFoldVersions(flat).back(); }  // the widest

namespace {
// The law's constants with a kernel for ages from two steps: the youngest folded point is two
// steps old when the history is summed (advance()).
std::shared_ptr<const FastFractionalMemory::Constants> onTwoSteps(const FastFractionalMemory::Constants& law, double step) {
  auto kernel = std::make_shared<const SumOfExponentials>(law.kernel->alpha(), 2 * step, law.kernel->horizon());
  return std::make_shared<const FastFractionalMemory::Constants>(law.a, law.scheme, std::move(kernel));
}
}  // namespace

bool FixedStepMemory::fits(const FastFractionalMemory::Constants& constants, double step) {
  return std::isfinite(step) && step > 0 && constants.kernel->delta() <= step && 2 * step < constants.kernel->horizon();
}

FixedStepMemory::FixedStepMemory(const FastFractionalMemory::Constants& law, double step) : step_(step) {
  if (!fits(law, step_))
    throw std::invalid_argument("FixedStepMemory: the step " + std::to_string(step) +
                                " s must be finite, at least the kernel's delta and less than half its horizon");
  constants_ = onTwoSteps(law, step_);
  const SumOfExponentials& kernel = *constants_->kernel;
  const std::size_t n = kernel.size();
  derivativeL1_ = constants_->range == FastFractionalMemory::Constants::Range::BelowOne &&
                  constants_->scheme == FractionalScheme::L1;
  sumAndFold_ = fixedStep::sumAndFoldHere(derivativeL1_);  // the L1 scheme's density is flat
  const std::size_t used = derivativeL1_ ? n + 3 : n;  // the compact record's points and count in its last lanes
  blocks_ = (used + fixedStep::blockLanes - 1) / fixedStep::blockLanes;
  const std::size_t lanes = this->lanes();
  factors_.assign(4 * lanes, 0.0);
  static_assert(sizeof(Header) == 64 && fixedStep::blockLanes * sizeof(double) == 64,
                "a record's header and each block of its lanes are one cache line");
  oneStepPower_ = std::pow(step_, constants_->p);
  twoStepPower_ = std::pow(2 * step_, constants_->p);
  inverseStep_ = 1 / step_;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = kernel.rates()[i];
    factors_[i] = kernel.weights()[i] * std::exp(-2 * s * step_);
    factors_[lanes + i] = std::exp(-s * step_);
    factors_[2 * lanes + i] = exponential::decayIntegral(s, step_);
    factors_[3 * lanes + i] = exponential::rampIntegral(s, step_);
  }
  if (derivativeL1_)
    for (std::size_t i = accumulatorLanes(); i < lanes; ++i) factors_[lanes + i] = 1.0;  // h * 1 + 0: unchanged
}

std::uint64_t FixedStepMemory::committed(const Record& r) const {
  return compact() ? static_cast<std::uint64_t>(lanes(r)[countLane()]) : header(r).committed;
}

FixedStepMemory::Points FixedStepMemory::points(const Record& r) const {
  if (!compact()) {
    const Header& head = header(r);
    return {head.tb, head.rateAtBegin,
            {head.committed <= 2 ? head.tb : head.newer.t - step_, head.olderOverlap, head.olderRate}, head.newer,
            head.committed};
  }
  const double* x = lanes(r);
  const double unknown = std::numeric_limits<double>::quiet_NaN();  // not kept
  const auto count = static_cast<std::uint64_t>(x[countLane()]);
  const double tb = count < 3 ? x[0] : unknown, newerTime = count < 3 ? x[1] : unknown;
  return {tb, unknown, {tb, x[olderLane()], unknown}, {newerTime, x[newerLane()], unknown}, count};
}

void FixedStepMemory::setPoints(Record& r, const Points& p) const {
  if (!compact()) {
    header(r) = Header{p.tb, p.rateAtBegin, p.newer, p.older.overlap, p.older.rate, p.committed};
    return;
  }
  double* x = lanes(r);
  x[newerLane()] = p.newer.overlap;
  x[olderLane()] = p.older.overlap;
  x[countLane()] = static_cast<double>(p.committed);
  if (p.committed < 3) {  // the accumulators are 0 until the first fold: lanes 0 and 1 hold the times
    x[0] = p.tb;
    x[1] = p.newer.t;
  }
}

void FixedStepMemory::begin(Record& r, const NormalSample& atBegin) const {
  double* h = lanes(r);
  for (std::size_t i = 0; i < lanes(); ++i) h[i] = 0.0;
  setPoints(r, Points{atBegin.t, atBegin.rate, atBegin, atBegin, 1});
}

void FixedStepMemory::foldFirst(Record& r, const NormalSample& before, const NormalSample& newer) const {
  double* h = lanes(r);
  for (std::size_t i = 0; i < accumulatorLanes(); ++i) h[i] = 0.0;  // the compact record's times too
  const double d = newer.t - before.t;
  if (!(d > 0)) return;  // t_1 = t_b: nothing to fold
  const FastFractionalMemory::Constants& k = *constants_;
  const FastFractionalMemory::Constants::Density g = k.density(before, newer);
  const std::vector<double>& rate = k.kernel->rates();
  for (std::size_t i = 0; i < rate.size(); ++i) {
    h[i] = g.constant * exponential::decayIntegral(rate[i], d);
    if (g.ramp != 0) h[i] -= g.ramp * exponential::rampIntegral(rate[i], d);
  }
}

void FixedStepMemory::notOneStep(double last, const NormalSample& s) const {
  throw std::logic_error("FixedStepMemory: a point " + std::to_string(s.t - last) + " s after the last, not one step of " +
                         std::to_string(step_) + " s");
}

double FixedStepMemory::advanceFirst(Record& r, const NormalSample& s, const StepSpan& span) const {
  const FastFractionalMemory::Constants& k = *constants_;
  Points p = points(r);
  double window = 0;
  if (p.committed == 1) {  // the window: t_b alone
    if (s.t > p.newer.t) window = k.windowTerm(p.newer, s, s.t, std::pow(s.t - p.tb, k.p), 0.0);
    p.newer = s;  // the older point stays t_b
  } else {  // [t_b, t_1] and [t_1, s]; nothing folded yet: the history at s is 0
    if (!oneStepAfter(p.newer.t, s)) notOneStep(p.newer.t, s);
    const NormalSample& before = p.older;  // t_b
    if (p.newer.t > before.t) window += k.windowTerm(before, p.newer, s.t, std::pow(s.t - before.t, k.p), oneStepPower_);
    window += k.windowTerm(p.newer, s, s.t, oneStepPower_, 0.0);
    foldFirst(r, before, p.newer);
    p.older = p.newer;  // s committed: newer becomes the older point
    p.newer = s;
  }
  ++p.committed;
  setPoints(r, p);
  return k.value(window, 0.0, p.tb, p.rateAtBegin, span, s.t);
}

void FixedStepMemory::save(const Record& r, StateWriter& out) const {
  const Points p = points(r);
  out.putDouble(p.tb);
  out.putDouble(p.rateAtBegin);
  FastFractionalMemory::saveSample(out, p.older);
  FastFractionalMemory::saveSample(out, p.newer);
  out.putCount(p.committed);
  out.putInt(static_cast<std::int64_t>(exponentials()));
  const double* h = lanes(r);
  for (std::size_t i = 0; i < exponentials(); ++i) out.putDouble(p.committed < 3 ? 0.0 : h[i]);
}

void FixedStepMemory::restore(Record& r, StateReader& in) const {
  Points read;
  read.tb = in.getDouble();
  read.rateAtBegin = in.getDouble();
  read.older = FastFractionalMemory::restoreSample(in);  // its time follows from the others (points())
  read.newer = FastFractionalMemory::restoreSample(in);
  read.committed = in.getCount();
  const std::int64_t saved = in.getInt();  // its exponentials
  if (read.committed < 1 || saved != static_cast<std::int64_t>(exponentials()))
    throw StateArchiveError("a fixed-step fractional memory holds " + std::to_string(read.committed) + " points and " +
                            std::to_string(saved) + " exponentials (expected at least 1 and " +
                            std::to_string(exponentials()) + ")");
  std::vector<double> h(lanes(), 0.0);  // the lanes past the kernel's are 0
  for (std::size_t i = 0; i < exponentials(); ++i) h[i] = in.getDouble();
  double* into = lanes(r);
  for (std::size_t i = 0; i < h.size(); ++i) into[i] = h[i];
  setPoints(r, read);
}

}  // namespace fracviz
