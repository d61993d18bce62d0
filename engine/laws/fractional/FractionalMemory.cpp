#include "engine/laws/fractional/FractionalMemory.hpp"
#include "engine/core/StateArchive.hpp"

#include <gsl/gsl_sf_gamma.h>

#include <cmath>
#include <stdexcept>

namespace fracviz {

FractionalMemory::FractionalMemory(double order, FractionalScheme scheme, const NormalSample& atBegin)
    : a_(order), scheme_(scheme) {
  if (!(order > -2.0 && order < 2.0) || order == 0.0 || order == 1.0)
    throw std::invalid_argument("FractionalMemory: order must be non-integer in (-2, 2)");
  if (a_ < 0) {
    const double beta = -a_;
    invGamma1_ = 1.0 / gsl_sf_gamma(beta + 1.0);
    invGamma2_ = 1.0 / gsl_sf_gamma(beta + 2.0);
  } else {
    const int n = a_ < 1 ? 1 : 2;
    invGamma1_ = 1.0 / gsl_sf_gamma(n - a_ + 1.0);
    invGamma2_ = 1.0 / gsl_sf_gamma(2.0 - a_);
  }
  append(atBegin);
}

void FractionalMemory::append(const NormalSample& s) {
  t_.push_back(s.t);
  z_.push_back(s.overlap);
  rate_.push_back(s.rate);
}

void FractionalMemory::save(StateWriter& out) const {
  out.putDoubles(t_);
  out.putDoubles(z_);
  out.putDoubles(rate_);
}

void FractionalMemory::restore(StateReader& in) {
  std::vector<double> t = in.getDoubles(), z = in.getDoubles(), rate = in.getDoubles();
  if (t.empty() || z.size() != t.size() || rate.size() != t.size())
    throw StateArchiveError("a fractional memory's history has " + std::to_string(t.size()) + " times, " +
                            std::to_string(z.size()) + " overlaps and " + std::to_string(rate.size()) + " rates");
  t_ = std::move(t);
  z_ = std::move(z);
  rate_ = std::move(rate);
}

double FractionalMemory::evaluate(const NormalSample& s, const StepSpan& span) const {
  if (a_ < 0) return integral(s);
  if (a_ < 1) return derivativeBelowOne(s);
  return derivativeAboveOne(s, span);
}

template <class OnInterval>
void FractionalMemory::forEachInterval(const NormalSample& s, OnInterval onInterval) const {
  const std::size_t n = t_.size();
  for (std::size_t l = 1; l < n; ++l)
    if (t_[l] > t_[l - 1])
      onInterval(NormalSample{t_[l - 1], z_[l - 1], rate_[l - 1]}, NormalSample{t_[l], z_[l], rate_[l]});
  if (s.t > t_[n - 1]) onInterval(NormalSample{t_[n - 1], z_[n - 1], rate_[n - 1]}, s);
}

// eq45 with n = 1 after summation by parts: sum_l A_l [(t - t_{l-1})^p - (t - t_l)^p] / Gamma(2 - a).
// The initial term zeta(t_b) (t - t_b)^-a / Gamma(1 - a) vanishes: zeta(t_b) = 0 by Def. 1.
double FractionalMemory::derivativeBelowOne(const NormalSample& s) const {
  const double p = 1.0 - a_;
  double sum = 0;
  forEachInterval(s, [&](const NormalSample& from, const NormalSample& to) {
    sum += interval::derivativeTerm(interval::slope(from, to, scheme_), from, to, s.t, p);  // A_l
  });
  return sum * invGamma1_;  // eq45
}

// n = 2: Caputo part with zeta'' piecewise constant (difference quotient of zeta' per interval),
// plus the initial term zeta'(t_b) (t - t_b)^(1-a) / Gamma(2-a) of eq32, integrated over the step.
double FractionalMemory::derivativeAboveOne(const NormalSample& s, const StepSpan& span) const {
  const double p = 2.0 - a_;
  double sum = 0;
  forEachInterval(s, [&](const NormalSample& from, const NormalSample& to) {
    sum += interval::derivativeTerm(interval::curvature(from, to), from, to, s.t, p);  // A_l
  });
  const double caputo = sum * invGamma1_;  // eq45, n = 2

  // mean of (t - t_b)^(1-a) / Gamma(2-a) over the step
  return rate_.front() * interval::initialKernel(t_.front(), span, s.t, a_, invGamma1_, invGamma2_) + caputo;
}

// Riemann-Liouville integral of order beta = -a (eq34), discretised by eq46.
double FractionalMemory::integral(const NormalSample& s) const {
  const double beta = -a_;
  double sum = 0;
  forEachInterval(s, [&](const NormalSample& from, const NormalSample& to) {
    sum += interval::integralTerm(from, to, s.t, beta, scheme_, invGamma1_, invGamma2_);  // eq46
  });
  return sum;
}

}  // namespace fracviz
