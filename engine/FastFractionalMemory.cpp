#include "engine/FastFractionalMemory.hpp"
#include "engine/StateArchive.hpp"

#include <gsl/gsl_sf_gamma.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace fracviz {
namespace {

// int_0^D exp(-s v) dv = (1 - e^(-sD)) / s
double decayIntegral(double s, double d) { return -std::expm1(-s * d) / s; }

// int_0^D v exp(-s v) dv = D^2 (1 - e^(-x)(1 + x)) / x^2, x = s D; series below x = 1e-2 (cancellation).
double rampIntegral(double s, double d) {
  const double x = s * d;
  double f;
  if (x < 1e-2)
    f = 0.5 - x * (1.0 / 3.0 - x * (1.0 / 8.0 - x * (1.0 / 30.0 - x / 144.0)));
  else
    f = (-std::expm1(-x) - x * std::exp(-x)) / (x * x);
  return f * d * d;
}


// The per-exponential factors of one interval length d (fold) or one age (history), cached per
// thread for the last few (kernel, length) pairs: on uniform steps (the packing engine, World between
// events) every collision asks for the same few, and exp/expm1 of 116 rates per call were the fast
// memory's cost. The values are the same calls' results, so the sums are unchanged bit for bit.
// Least recently used first out: the one length of a uniform step stays while the irregular ones
// (a collision's first interval, from t_b inside a step) come and go.
struct Factors {
  std::uint64_t kernel = 0;  // SumOfExponentials::id(); 0: empty
  double length = 0;
  std::vector<double> first, second, third;
};

template <class Fill>
const Factors& cached(std::array<Factors, 4>& cache, const SumOfExponentials& k, double length, Fill fill) {
  std::size_t at = 0;
  while (at < cache.size() && !(cache[at].kernel == k.id() && cache[at].length == length)) ++at;
  if (at == cache.size()) {  // a miss: refill the least recently used
    at = cache.size() - 1;
    cache[at].kernel = k.id();
    cache[at].length = length;
    fill(cache[at]);
  }
  std::rotate(cache.begin(), cache.begin() + static_cast<std::ptrdiff_t>(at), cache.begin() + static_cast<std::ptrdiff_t>(at) + 1);
  return cache.front();  // the most recently used first
}

// exp(-s_i d), decayIntegral(s_i, d), rampIntegral(s_i, d).
const Factors& foldFactors(const SumOfExponentials& k, double d) {
  thread_local std::array<Factors, 4> cache;
  return cached(cache, k, d, [&](Factors& f) {
    const std::vector<double>& rate = k.rates();
    f.first.resize(rate.size());
    f.second.resize(rate.size());
    f.third.resize(rate.size());
    for (std::size_t i = 0; i < rate.size(); ++i) {
      f.first[i] = std::exp(-rate[i] * d);
      f.second[i] = decayIntegral(rate[i], d);
      f.third[i] = rampIntegral(rate[i], d);
    }
  });
}

// w_i exp(-s_i age).
const Factors& historyFactors(const SumOfExponentials& k, double age) {
  thread_local std::array<Factors, 4> cache;
  return cached(cache, k, age, [&](Factors& f) {
    const std::vector<double>& rate = k.rates();
    const std::vector<double>& weight = k.weights();
    f.first.resize(rate.size());
    for (std::size_t i = 0; i < rate.size(); ++i) f.first[i] = weight[i] * std::exp(-rate[i] * age);
  });
}

double exponentOf(double order) {
  if (order < 0) return 1.0 + order;  // (t - tau)^(beta - 1), beta = -a
  if (order < 1) return order;        // (t - tau)^-a on zeta'
  return order - 1.0;                 // (t - tau)^(1-a) on zeta''
}

}  // namespace

bool FastFractionalMemory::available(double order) {
  if (!(order > -1.0 && order < 2.0) || order == 0.0 || order == 1.0) return false;
  const double alpha = exponentOf(order);  // as computed: 1 + a rounds to 1 for a -> 0-
  return alpha >= smallestExponent && alpha < 1.0;
}

double FastFractionalMemory::kernelExponent(double order) {
  if (!available(order))
    throw std::invalid_argument("FastFractionalMemory: order must be non-integer in (-1, 2), with a kernel exponent in [1e-7, 1)");
  return exponentOf(order);
}

FastFractionalMemory::FastFractionalMemory(double order, FractionalScheme scheme, const NormalSample& atBegin,
                                           std::shared_ptr<const SumOfExponentials> kernel)
    : a_(order), scheme_(scheme), kernel_(std::move(kernel)), tb_(atBegin.t), rateAtBegin_(atBegin.rate) {
  const double alpha = kernelExponent(order);
  if (!kernel_ || kernel_->alpha() != alpha)
    throw std::invalid_argument("FastFractionalMemory: the kernel's exponent must be kernelExponent(order)");
  if (a_ < 0) {
    range_ = Range::Integral;
    p_ = -a_;
    invGamma1_ = 1.0 / gsl_sf_gamma(p_ + 1.0);
    invGamma2_ = 1.0 / gsl_sf_gamma(p_ + 2.0);
  } else {
    range_ = a_ < 1 ? Range::BelowOne : Range::AboveOne;
    const int n = a_ < 1 ? 1 : 2;
    p_ = n - a_;
    invGamma1_ = 1.0 / gsl_sf_gamma(n - a_ + 1.0);
    invGamma2_ = 1.0 / gsl_sf_gamma(2.0 - a_);
  }
  invGammaHistory_ = 1.0 / gsl_sf_gamma(1.0 - alpha);
  accumulator_.assign(kernel_->size(), 0.0);
  append(atBegin);
}

void FastFractionalMemory::append(const NormalSample& s) {
  if (count_ == windowCapacity) {  // more than windowCapacity - 1 commits within delta
    fold();
    ++earlyFolds_;
  }
  window_[count_++] = s;
  ++committed_;
  const double delta = kernel_->delta();
  while (count_ >= 2 && s.t - window_[1].t >= delta) fold();
}

void FastFractionalMemory::fold() {
  const NormalSample from = window_[0], to = window_[1];
  const double d = to.t - from.t;
  if (d > 0) {
    // g on the interval: constant (A_l of eq45; B_l of eq46, paper) or linear (eq46, L1).
    double constant = 0, ramp = 0;  // g(tau) = constant - ramp (t_l - tau)
    switch (range_) {
      case Range::BelowOne: constant = interval::slope(from, to, scheme_); break;
      case Range::AboveOne: constant = interval::curvature(from, to); break;
      case Range::Integral:
        constant = to.overlap;
        if (scheme_ == FractionalScheme::L1) ramp = (to.overlap - from.overlap) / d;
        break;
    }
    const Factors& f = foldFactors(*kernel_, d);
    for (std::size_t i = 0; i < accumulator_.size(); ++i) {
      double added = constant * f.second[i];
      if (ramp != 0) added -= ramp * f.third[i];
      accumulator_[i] = accumulator_[i] * f.first[i] + added;
    }
  }
  std::copy(window_.begin() + 1, window_.begin() + static_cast<std::ptrdiff_t>(count_), window_.begin());
  --count_;
}

double FastFractionalMemory::history(double t) const {
  const double age = t - window_[0].t;
  if (window_[0].t == tb_) return 0.0;  // nothing folded yet
  const std::vector<double>& weighted = historyFactors(*kernel_, age).first;
  double sum = 0;
  for (std::size_t i = 0; i < accumulator_.size(); ++i) sum += weighted[i] * accumulator_[i];
  return sum;
}

double FastFractionalMemory::evaluate(const NormalSample& s, const StepSpan& span) const {
  double local = 0;  // the window's intervals, the last one ending at the trial point s (exact sums)
  auto onInterval = [&](const NormalSample& from, const NormalSample& to) {
    switch (range_) {
      case Range::BelowOne: local += interval::derivativeTerm(interval::slope(from, to, scheme_), from, to, s.t, p_); break;
      case Range::AboveOne: local += interval::derivativeTerm(interval::curvature(from, to), from, to, s.t, p_); break;
      case Range::Integral:
        local += interval::integralTerm(from, to, s.t, p_, scheme_, invGamma1_, invGamma2_);
        break;
    }
  };
  for (std::size_t l = 1; l < count_; ++l)
    if (window_[l].t > window_[l - 1].t) onInterval(window_[l - 1], window_[l]);
  if (s.t > window_[count_ - 1].t) onInterval(window_[count_ - 1], s);

  const double older = history(s.t) * invGammaHistory_;
  switch (range_) {
    case Range::BelowOne: return local * invGamma1_ + older;  // eq45, n = 1
    case Range::AboveOne:                                      // eq45, n = 2, + eq32's initial term
      return rateAtBegin_ * interval::initialKernel(tb_, span, s.t, a_, invGamma1_, invGamma2_) +
             (local * invGamma1_ + older);
    case Range::Integral: return local + older;  // eq46
  }
  return 0.0;
}

// Fixed size: no lengths but the two that restore() checks before reading on.
void FastFractionalMemory::save(StateWriter& out) const {
  out.putDouble(tb_);
  out.putDouble(rateAtBegin_);
  out.putInt(static_cast<std::int64_t>(count_));
  out.putInt(static_cast<std::int64_t>(accumulator_.size()));
  for (const NormalSample& p : window_) {  // all windowCapacity points, the unused ones too
    out.putDouble(p.t);
    out.putDouble(p.overlap);
    out.putDouble(p.rate);
  }
  for (double h : accumulator_) out.putDouble(h);
  out.putCount(committed_);
  out.putCount(earlyFolds_);
}

void FastFractionalMemory::restore(StateReader& in) {
  const double tb = in.getDouble(), rateAtBegin = in.getDouble();
  const std::int64_t count = in.getInt(), exponentials = in.getInt();
  if (count < 1 || count > static_cast<std::int64_t>(windowCapacity) ||
      exponentials != static_cast<std::int64_t>(accumulator_.size()))
    throw StateArchiveError("a fast fractional memory holds " + std::to_string(count) + " window points and " +
                            std::to_string(exponentials) + " exponentials (expected 1 to " +
                            std::to_string(windowCapacity) + " and " + std::to_string(accumulator_.size()) + ")");
  std::array<NormalSample, windowCapacity> window{};
  for (NormalSample& p : window) {
    p.t = in.getDouble();
    p.overlap = in.getDouble();
    p.rate = in.getDouble();
  }
  std::vector<double> accumulator(accumulator_.size());
  for (double& h : accumulator) h = in.getDouble();
  const std::uintmax_t committed = in.getCount(), earlyFolds = in.getCount();
  tb_ = tb;
  rateAtBegin_ = rateAtBegin;
  count_ = static_cast<std::size_t>(count);
  window_ = window;
  accumulator_ = std::move(accumulator);
  committed_ = static_cast<std::size_t>(committed);
  earlyFolds_ = earlyFolds;
}

}  // namespace fracviz
