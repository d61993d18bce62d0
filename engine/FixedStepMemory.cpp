#include "engine/FixedStepMemory.hpp"
#include "engine/ExponentialIntervals.hpp"
#include "engine/StateArchive.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace fracviz {

// A step that does not fold reads the first line (hotLines()): the second starts at rateAtBegin.
static_assert(offsetof(FixedStepMemory::Record, rateAtBegin) == 64 && sizeof(FixedStepMemory::Record) == 88);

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
  const FastFractionalMemory::Constants& k = *constants_;
  const SumOfExponentials& kernel = *k.kernel;
  const std::size_t n = kernel.size();
  recordBytes_ = (sizeof(Record) + n * sizeof(double) + 63) / 64 * 64;
  aboveOne_ = k.range == FastFractionalMemory::Constants::Range::AboveOne;
  ramps_ = k.range == FastFractionalMemory::Constants::Range::Integral && k.scheme == FractionalScheme::L1;
  hotLines_ = aboveOne_ || ramps_ ? 2 : 1;
  for (std::size_t j = 0; j < 3; ++j) stepPower_[j] = std::pow(static_cast<double>(j + 1) * step_, k.p);
  for (std::size_t j = 0; j < 3; ++j) {  // the interval from j + 1 to j steps before the trial time
    const double ua = static_cast<double>(j + 1) * step_, ub = static_cast<double>(j) * step_;
    const double atFrom = stepPower_[j], atTo = j == 0 ? 0.0 : stepPower_[j - 1];
    constantTerm_[j] = k.windowTerm(Density{1.0, 0.0}, ua, ub, atFrom, atTo);
    rampTerm_[j] = k.windowTerm(Density{0.0, 1.0}, ua, ub, atFrom, atTo);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double s = kernel.rates()[i], w = kernel.weights()[i];
    decay_.push_back(std::exp(-s * step_));
    flat_.push_back(exponential::decayIntegral(s, step_));
    sloped_.push_back(exponential::rampIntegral(s, step_));
    twoStepDecay_.push_back(std::exp(-2 * s * step_));
    olderFlat_.push_back(decay_.back() * flat_.back());
    olderSloped_.push_back(decay_.back() * sloped_.back());
    twoStepWeight_.push_back(w * std::exp(-2 * s * step_));
    threeStepWeight_.push_back(w * std::exp(-3 * s * step_));
  }
}

void FixedStepMemory::begin(Record& r, const NormalSample& atBegin) const {
  r = Record{};
  r.newer = atBegin;
  r.committed = 1;
  r.tb = atBegin.t;
  r.rateAtBegin = atBegin.rate;
  double* h = accumulators(r);
  for (std::size_t i = 0; i < decay_.size(); ++i) h[i] = 0.0;
}

void FixedStepMemory::notOneStep(const Record& r, const NormalSample& s) const {
  throw std::logic_error("FixedStepMemory: a point " + std::to_string(s.t - r.newer.t) + " s after the last, not one step of " +
                         std::to_string(step_) + " s");
}

void FixedStepMemory::notAlternating(bool folding) {
  throw std::logic_error(std::string("FixedStepMemory: a step that ") + (folding ? "folds" : "does not fold") +
                         " after one that " + (folding ? "did not" : "did") + " was expected (or the history is not finite)");
}

double FixedStepMemory::advanceFirst(Record& r, const NormalSample& s, const StepSpan& span, bool folding) const {
  const FastFractionalMemory::Constants& k = *constants_;
  const double sinceBegin = s.t - r.tb;
  if (r.committed == 1) {  // the first interval [t_b, s], shorter than a step; none if s is t_b
    const bool some = s.t > r.newer.t;
    const Density g = some ? k.density(r.newer, s) : Density{};
    const double window = some ? k.windowTerm(g, sinceBegin, 0.0, std::pow(sinceBegin, k.p), 0.0) : 0.0;
    // The window's newest interval: its only one after a step that folds, else the second after
    // one of density 0 (before t_b). Nothing is folded yet.
    const std::size_t at = folding ? 0 : 1;
    r.density[at] = g.constant;
    r.ramp[at] = g.ramp;
    r.nextHistory = folding ? 0.0 : std::numeric_limits<double>::quiet_NaN();
    r.newer = s;
    ++r.committed;
    return value(r, window, 0.0, span, s.t);
  }
  // committed 2, or 3 and folding: the first interval ends `ends` steps before s, in the window's
  // second place after a step that did not fold and t_1 (committed 2), else in its first.
  if (!oneStepAfter(r, s)) notOneStep(r, s);
  if (!alternates(r, folding)) notAlternating(folding);
  const std::size_t ends = r.committed - 1, at = r.committed == 2 && folding ? 1 : 0;
  const Density first{r.density[at], r.ramp[at]}, g = k.density(r.newer, s);
  double window = windowTerm(g.constant, g.ramp, 0) +
                  k.windowTerm(first, sinceBegin, static_cast<double>(ends) * step_, std::pow(sinceBegin, k.p),
                               stepPower_[ends - 1]);
  if (ends == 2) window += windowTerm(r.density[1], r.ramp[1], 1);  // [t_1, t_1 + h]
  double history = 0;
  if (!folding) {  // committed 2
    history = r.nextHistory;
    r.nextHistory = std::numeric_limits<double>::quiet_NaN();
    r.density[1] = g.constant;
    r.ramp[1] = g.ramp;
  } else {  // the first fold: [t_b, t_1] with factors of its own length, and [t_1, t_1 + h] if in the window
    const double firstEnd = r.newer.t - static_cast<double>(ends - 1) * step_, length = std::max(0.0, firstEnd - r.tb);
    const std::vector<double>& rate = k.kernel->rates();
    double* h = accumulators(r);  // zero so far: so is the history at s
    double next = 0;
    for (std::size_t i = 0; i < rate.size(); ++i) {
      double v = 0;
      if (length > 0) v = first.constant * exponential::decayIntegral(rate[i], length) -
                          first.ramp * exponential::rampIntegral(rate[i], length);
      if (ends == 2) v = v * decay_[i] + (r.density[1] * flat_[i] - r.ramp[1] * sloped_[i]);
      h[i] = v;
      next += twoStepWeight_[i] * v;
    }
    r.nextHistory = next;
    r.density[0] = g.constant;
    r.ramp[0] = g.ramp;
    r.density[1] = r.ramp[1] = 0;
  }
  r.newer = s;
  ++r.committed;
  return value(r, window, history, span, s.t);
}

void FixedStepMemory::save(const Record& r, StateWriter& out) const {
  out.putDouble(r.tb);
  out.putDouble(r.rateAtBegin);
  FastFractionalMemory::saveSample(out, r.newer);
  for (double v : {r.density[0], r.density[1], r.ramp[0], r.ramp[1], r.nextHistory}) out.putDouble(v);
  out.putCount(r.committed);
  out.putInt(static_cast<std::int64_t>(decay_.size()));
  const double* h = accumulators(r);
  for (std::size_t i = 0; i < decay_.size(); ++i) out.putDouble(h[i]);
}

void FixedStepMemory::restore(Record& r, StateReader& in) const {
  Record read;
  read.tb = in.getDouble();
  read.rateAtBegin = in.getDouble();
  read.newer = FastFractionalMemory::restoreSample(in);
  for (double* v : {&read.density[0], &read.density[1], &read.ramp[0], &read.ramp[1], &read.nextHistory}) *v = in.getDouble();
  read.committed = in.getCount();
  const std::int64_t exponentials = in.getInt();
  if (read.committed < 1 || exponentials != static_cast<std::int64_t>(decay_.size()))
    throw StateArchiveError("a fixed-step fractional memory holds " + std::to_string(read.committed) + " points and " +
                            std::to_string(exponentials) + " exponentials (expected at least 1 and " +
                            std::to_string(decay_.size()) + ")");
  std::vector<double> h;
  for (std::size_t i = 0; i < decay_.size(); ++i) h.push_back(in.getDouble());
  r = read;
  double* into = accumulators(r);
  for (std::size_t i = 0; i < h.size(); ++i) into[i] = h[i];
}

}  // namespace fracviz
