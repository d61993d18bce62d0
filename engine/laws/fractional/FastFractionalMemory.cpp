#include "engine/laws/fractional/FastFractionalMemory.hpp"
#include "engine/laws/fractional/ExponentialIntervals.hpp"
#include "engine/core/StateArchive.hpp"

#include <gsl/gsl_sf_gamma.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace fracviz {
namespace {

// The per-exponential factors of one interval length d (fold) or one age (history), cached per
// thread for the last few (kernel, length) pairs: on uniform steps (the packing engine, World between
// events) every collision asks for the same few, and exp/expm1 of every rate per call were the fast
// memory's cost. The values are the same calls' results, so the sums are unchanged bit for bit.
// Least recently used first out: the one length of a uniform step stays while the irregular ones
// (a collision's first interval, from t_b inside a step) come and go.
struct Factors {
  std::uint64_t kernel = 0;  // SumOfExponentials::id(); 0: empty
  double length = 0;
  std::vector<double> first, second, third;
};

// The per-thread caches below: the entry `matches` accepts, else the least recently used one refilled
// by `fill`; either way moved to the front (the most recently used first).
template <class Entry, std::size_t N, class Matches, class Fill>
const Entry& cached(std::array<Entry, N>& cache, Matches matches, Fill fill) {
  std::size_t at = 0;
  while (at < N && !matches(cache[at])) ++at;
  if (at == N) {  // a miss
    at = N - 1;
    fill(cache[at]);
  }
  std::rotate(cache.begin(), cache.begin() + static_cast<std::ptrdiff_t>(at), cache.begin() + static_cast<std::ptrdiff_t>(at) + 1);
  return cache.front();
}

// The factors of kernel k for one length: a cached entry, else `fill` computes them.
template <class Fill>
const Factors& cachedFactors(std::array<Factors, 4>& cache, const SumOfExponentials& k, double length, Fill fill) {
  return cached(
      cache, [&](const Factors& f) { return f.kernel == k.id() && f.length == length; },
      [&](Factors& f) {
        f.kernel = k.id();
        f.length = length;
        fill(f);
      });
}

// exp(-s_i d), decayIntegral(s_i, d), rampIntegral(s_i, d).
const Factors& foldFactors(const SumOfExponentials& k, double d) {
  thread_local std::array<Factors, 4> cache;
  return cachedFactors(cache, k, d, [&](Factors& f) {
    const std::vector<double>& rate = k.rates();
    f.first.resize(rate.size());
    f.second.resize(rate.size());
    f.third.resize(rate.size());
    for (std::size_t i = 0; i < rate.size(); ++i) {
      f.first[i] = std::exp(-rate[i] * d);
      f.second[i] = exponential::decayIntegral(rate[i], d);
      f.third[i] = exponential::rampIntegral(rate[i], d);
    }
  });
}

// w_i exp(-s_i age).
const Factors& historyFactors(const SumOfExponentials& k, double age) {
  thread_local std::array<Factors, 4> cache;
  return cachedFactors(cache, k, age, [&](Factors& f) {
    const std::vector<double>& rate = k.rates();
    const std::vector<double>& weight = k.weights();
    f.first.resize(rate.size());
    for (std::size_t i = 0; i < rate.size(); ++i) f.first[i] = weight[i] * std::exp(-rate[i] * age);
  });
}

// (t - t_l)^p for a window point t_l, at the trial time t. On uniform steps the same few ages come
// back at every evaluation of every collision, so the last few are kept per thread (the values pow
// gives, bit for bit). pow(0, p) = 0: the trial point itself.
double windowPower(double age, double p) {
  if (age == 0.0) return 0.0;
  struct Power {
    double p = -1, age = -1, value = 0;
  };
  thread_local std::array<Power, 4> cache;
  return cached(
             cache, [&](const Power& e) { return e.age == age && e.p == p; },
             [&](Power& e) { e = Power{p, age, std::pow(age, p)}; })
      .value;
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

FastFractionalMemory::Constants::Constants(double order, FractionalScheme lawScheme,
                                           std::shared_ptr<const SumOfExponentials> lawKernel)
    : a(order), scheme(lawScheme), kernel(std::move(lawKernel)) {
  const double alpha = kernelExponent(order);
  if (!kernel || kernel->alpha() != alpha)
    throw std::invalid_argument("FastFractionalMemory: the kernel's exponent must be kernelExponent(order)");
  if (kernel->size() > maxExponentials)
    throw std::invalid_argument("FastFractionalMemory: the kernel has " + std::to_string(kernel->size()) +
                                " exponentials, more than the " + std::to_string(maxExponentials) + " it holds");
  if (a < 0) {
    range = Range::Integral;
    p = -a;
    invGamma1 = 1.0 / gsl_sf_gamma(p + 1.0);
    invGamma2 = 1.0 / gsl_sf_gamma(p + 2.0);
  } else {
    range = a < 1 ? Range::BelowOne : Range::AboveOne;
    const int n = a < 1 ? 1 : 2;
    p = n - a;
    invGamma1 = 1.0 / gsl_sf_gamma(n - a + 1.0);
    invGamma2 = 1.0 / gsl_sf_gamma(2.0 - a);
  }
  invGammaHistory = 1.0 / gsl_sf_gamma(1.0 - alpha);
}

FastFractionalMemory::FastFractionalMemory(std::shared_ptr<const Constants> constants, const NormalSample& atBegin)
    : constants_(std::move(constants)), tb_(atBegin.t), rateAtBegin_(atBegin.rate) {
  if (!constants_) throw std::invalid_argument("FastFractionalMemory: no constants");
  exponentials_ = static_cast<std::uint32_t>(constants_->kernel->size());
  append(atBegin);
}

FastFractionalMemory::FastFractionalMemory(double order, FractionalScheme scheme, const NormalSample& atBegin,
                                           std::shared_ptr<const SumOfExponentials> kernel)
    : FastFractionalMemory(std::make_shared<const Constants>(order, scheme, std::move(kernel)), atBegin) {}

void FastFractionalMemory::append(const NormalSample& s) {
  if (count_ == windowCapacity) {  // more than windowCapacity - 1 commits within delta
    fold();
    ++earlyFolds_;
  }
  window_[count_++] = s;
  ++committed_;
  const double delta = constants_->kernel->delta();
  while (count_ >= 2 && s.t - window_[1].t >= delta) fold();
}

void FastFractionalMemory::fold() {
  const NormalSample from = window_[0], to = window_[1];
  const double d = to.t - from.t;
  if (d > 0) {
    const Constants& k = *constants_;
    const Constants::Density g = k.density(from, to);
    const Factors& f = foldFactors(*k.kernel, d);
    const double *decay = f.first.data(), *flat = f.second.data(), *sloped = f.third.data();
    double* h = accumulator_.data();
    if (g.ramp == 0) {
      for (std::size_t i = 0; i < exponentials_; ++i) h[i] = h[i] * decay[i] + g.constant * flat[i];
    } else {
      for (std::size_t i = 0; i < exponentials_; ++i) h[i] = h[i] * decay[i] + (g.constant * flat[i] - g.ramp * sloped[i]);
    }
  }
  for (std::size_t l = 1; l < count_; ++l) window_[l - 1] = window_[l];  // a point or two: no memmove call
  --count_;
}

double FastFractionalMemory::history(double t) const {
  const double age = t - window_[0].t;
  if (window_[0].t == tb_) return 0.0;  // nothing folded yet
  const double* weighted = historyFactors(*constants_->kernel, age).first.data();
  const double* h = accumulator_.data();
  // Four partial sums: independent chains the processor overlaps (one chain waits an add's latency per term).
  double sum[4] = {0, 0, 0, 0};
  std::size_t i = 0;
  for (; i + 4 <= exponentials_; i += 4)
    for (std::size_t k = 0; k < 4; ++k) sum[k] += weighted[i + k] * h[i + k];
  for (; i < exponentials_; ++i) sum[0] += weighted[i] * h[i];
  return (sum[0] + sum[1]) + (sum[2] + sum[3]);
}

double FastFractionalMemory::evaluate(const NormalSample& s, const StepSpan& span) const {
  // The window's intervals, the last one ending at the trial point s (the exact sums' terms). Each
  // point's (t - t_l)^p once: interval l uses its two ends' (FractionalIntervals.hpp).
  const Constants& k = *constants_;
  std::array<double, windowCapacity + 1> power;
  for (std::size_t l = 0; l < count_; ++l) power[l] = windowPower(s.t - window_[l].t, k.p);
  power[count_] = 0.0;  // (t - t)^p
  double local = 0;
  for (std::size_t l = 1; l < count_; ++l)
    if (window_[l].t > window_[l - 1].t) local += k.windowTerm(window_[l - 1], window_[l], s.t, power[l - 1], power[l]);
  if (s.t > window_[count_ - 1].t) local += k.windowTerm(window_[count_ - 1], s, s.t, power[count_ - 1], power[count_]);
  return k.value(local, history(s.t), tb_, rateAtBegin_, span, s.t);
}

void FastFractionalMemory::saveSample(StateWriter& out, const NormalSample& p) {
  out.putDouble(p.t);
  out.putDouble(p.overlap);
  out.putDouble(p.rate);
}

NormalSample FastFractionalMemory::restoreSample(StateReader& in) {
  return NormalSample{in.getDouble(), in.getDouble(), in.getDouble()};  // braces: read left to right
}

// Fixed size: no lengths but the two that restore() checks before reading on.
void FastFractionalMemory::save(StateWriter& out) const {
  out.putDouble(tb_);
  out.putDouble(rateAtBegin_);
  out.putInt(static_cast<std::int64_t>(count_));
  out.putInt(static_cast<std::int64_t>(exponentials_));
  for (const NormalSample& p : window_) saveSample(out, p);  // all windowCapacity points, the unused ones too
  for (std::size_t i = 0; i < exponentials_; ++i) out.putDouble(accumulator_[i]);
  out.putCount(committed_);
  out.putCount(earlyFolds_);
}

void FastFractionalMemory::restore(StateReader& in) {
  const double tb = in.getDouble(), rateAtBegin = in.getDouble();
  const std::int64_t count = in.getInt(), exponentials = in.getInt();
  if (count < 1 || count > static_cast<std::int64_t>(windowCapacity) ||
      exponentials != static_cast<std::int64_t>(exponentials_))
    throw StateArchiveError("a fast fractional memory holds " + std::to_string(count) + " window points and " +
                            std::to_string(exponentials) + " exponentials (expected 1 to " +
                            std::to_string(windowCapacity) + " and " + std::to_string(exponentials_) + ")");
  std::array<NormalSample, windowCapacity> window{};
  for (NormalSample& p : window) p = restoreSample(in);
  std::array<double, maxExponentials> accumulator{};
  for (std::size_t i = 0; i < exponentials_; ++i) accumulator[i] = in.getDouble();
  const std::uintmax_t committed = in.getCount(), earlyFolds = in.getCount();
  tb_ = tb;
  rateAtBegin_ = rateAtBegin;
  count_ = static_cast<std::uint32_t>(count);
  window_ = window;
  accumulator_ = accumulator;
  committed_ = static_cast<std::size_t>(committed);
  earlyFolds_ = earlyFolds;
}

}  // namespace fracviz
