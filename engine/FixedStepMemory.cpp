#include "engine/FixedStepMemory.hpp"
#include "engine/ExponentialIntervals.hpp"
#include "engine/StateArchive.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace fracviz {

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
  recordBytes_ = (sizeof(Record) + n * sizeof(double) + 63) / 64 * 64;
  oneStepPower_ = std::pow(step_, constants_->p);
  twoStepPower_ = std::pow(2 * step_, constants_->p);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = kernel.rates()[i];
    decay_.push_back(std::exp(-s * step_));
    flat_.push_back(exponential::decayIntegral(s, step_));
    sloped_.push_back(exponential::rampIntegral(s, step_));
    twoStepWeight_.push_back(kernel.weights()[i] * std::exp(-2 * s * step_));
  }
}

void FixedStepMemory::begin(Record& r, const NormalSample& atBegin) const {
  r = Record{atBegin.t, atBegin.rate, atBegin, atBegin, 1};
  double* h = accumulators(r);
  for (std::size_t i = 0; i < decay_.size(); ++i) h[i] = 0.0;
}

void FixedStepMemory::foldFirst(Record& r) const {
  const double d = r.newer.t - r.older.t;
  if (!(d > 0)) return;  // t_1 = t_b: nothing to fold
  const FastFractionalMemory::Constants& k = *constants_;
  const FastFractionalMemory::Constants::Density g = k.density(r.older, r.newer);
  const std::vector<double>& rate = k.kernel->rates();
  double* h = accumulators(r);  // zero so far
  for (std::size_t i = 0; i < rate.size(); ++i) {
    h[i] = g.constant * exponential::decayIntegral(rate[i], d);
    if (g.ramp != 0) h[i] -= g.ramp * exponential::rampIntegral(rate[i], d);
  }
}

void FixedStepMemory::notOneStep(const Record& r, const NormalSample& s) const {
  throw std::logic_error("FixedStepMemory: a point " + std::to_string(s.t - r.newer.t) + " s after the last, not one step of " +
                         std::to_string(step_) + " s");
}

double FixedStepMemory::advanceFirst(Record& r, const NormalSample& s, const StepSpan& span) const {
  const FastFractionalMemory::Constants& k = *constants_;
  double window = 0;
  if (r.committed == 1) {  // the window: t_b alone
    if (s.t > r.newer.t) window = k.windowTerm(r.newer, s, s.t, std::pow(s.t - r.tb, k.p), 0.0);
    r.newer = s;
  } else {  // [t_b, t_1] and [t_1, s]; nothing folded yet: the history at s is 0
    if (!oneStepAfter(r, s)) notOneStep(r, s);
    if (r.newer.t > r.older.t) window += k.windowTerm(r.older, r.newer, s.t, std::pow(s.t - r.older.t, k.p), oneStepPower_);
    window += k.windowTerm(r.newer, s, s.t, oneStepPower_, 0.0);
    foldFirst(r);
    r.older = r.newer;
    r.newer = s;
  }
  ++r.committed;
  return k.value(window, 0.0, r.tb, r.rateAtBegin, span, s.t);
}

void FixedStepMemory::save(const Record& r, StateWriter& out) const {
  out.putDouble(r.tb);
  out.putDouble(r.rateAtBegin);
  FastFractionalMemory::saveSample(out, r.older);
  FastFractionalMemory::saveSample(out, r.newer);
  out.putCount(r.committed);
  out.putInt(static_cast<std::int64_t>(decay_.size()));
  const double* h = accumulators(r);
  for (std::size_t i = 0; i < decay_.size(); ++i) out.putDouble(h[i]);
}

void FixedStepMemory::restore(Record& r, StateReader& in) const {
  Record read;
  read.tb = in.getDouble();
  read.rateAtBegin = in.getDouble();
  read.older = FastFractionalMemory::restoreSample(in);
  read.newer = FastFractionalMemory::restoreSample(in);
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
