#pragma once
// One history interval's exact term in the sums of the fractional operator (eq45, eq46), shared
// by the exact memory (every interval) and the fast memory (the intervals of its exact window).
// `from`, `to`: the interval's end points (to.t > from.t); t: the evaluation time (t >= to.t).
// The Gamma factors are applied by the caller, once for the sum.
#include "engine/laws/NormalLaw.hpp"

#include <algorithm>
#include <cmath>

namespace fracviz {

// How zeta is represented on each history interval (docs/numerics.md):
//   L1:    zeta piecewise linear between the committed points (derivative: the L1 scheme, slope =
//          difference quotient; integral: product trapezoid). The default.
//   Paper: eq45/eq46 as written: A_l = zeta'(t_l), B_l = zeta(t_l), the value at each interval's
//          right end, held constant over the interval.
enum class FractionalScheme { L1, Paper };

namespace interval {

// A_l for 0 < a < 1: zeta' on the interval.
inline double slope(const NormalSample& from, const NormalSample& to, FractionalScheme scheme) {
  return scheme == FractionalScheme::L1 ? (to.overlap - from.overlap) / (to.t - from.t) : to.rate;
}
// A_l for 1 < a < 2: zeta'' on the interval (difference quotient of zeta', both schemes).
inline double curvature(const NormalSample& from, const NormalSample& to) {
  return (to.rate - from.rate) / (to.t - from.t);
}

// eq45 after summation by parts: A [(t - t_{l-1})^p - (t - t_l)^p], p = n - a; times 1/Gamma(n - a + 1).
// The powers given: atFrom = (t - t_{l-1})^p, atTo = (t - t_l)^p.
inline double derivativeTerm(double coefficient, double atFrom, double atTo) { return coefficient * (atFrom - atTo); }
inline double derivativeTerm(double coefficient, const NormalSample& from, const NormalSample& to, double t, double p) {
  return derivativeTerm(coefficient, std::pow(t - from.t, p), std::pow(t - to.t, p));
}

// eq46 for the Riemann-Liouville integral of order beta = -a. invGamma1 = 1/Gamma(beta+1),
// invGamma2 = 1/Gamma(beta+2). Paper: B_l = zeta(t_l) held over the interval. L1: zeta linear on the
// interval, the exact integral of (z0 + slope (tau - t0)) (t - tau)^(b-1) / Gamma(b)
// = (z0 + slope ua)(ua^b - ub^b) / Gamma(b+1) - slope (ua^(b+1) - ub^(b+1)) b / Gamma(b+2).
// The powers given: ka = (t - from.t)^beta, kb = (t - to.t)^beta.
inline double integralTerm(const NormalSample& from, const NormalSample& to, double t, double ka, double kb, double beta,
                           FractionalScheme scheme, double invGamma1, double invGamma2) {
  const double ua = t - from.t, ub = t - to.t;
  if (scheme == FractionalScheme::Paper) return to.overlap * (ka - kb) * invGamma1;  // eq46: B_l = zeta(t_l)
  const double slope = (to.overlap - from.overlap) / (to.t - from.t);
  return (from.overlap + slope * ua) * (ka - kb) * invGamma1 - slope * (ka * ua - kb * ub) * beta * invGamma2;
}
inline double integralTerm(const NormalSample& from, const NormalSample& to, double t, double beta,
                           FractionalScheme scheme, double invGamma1, double invGamma2) {
  return integralTerm(from, to, t, std::pow(t - from.t, beta), std::pow(t - to.t, beta), beta, scheme, invGamma1, invGamma2);
}

// 1 < a < 2: the kernel of eq32's initial term zeta'(t_b) (t - t_b)^(1-a) / Gamma(2-a), singular at t_b,
// as its exact mean over the step `span` (p = 2 - a, invGamma1 = 1/Gamma(3-a), invGamma2 = 1/Gamma(2-a)).
inline double initialKernel(double tb, const StepSpan& span, double t, double a, double invGamma1, double invGamma2) {
  const double p = 2.0 - a;
  if (span.to > span.from)
    return (std::pow(span.to - tb, p) - std::pow(std::max(span.from - tb, 0.0), p)) / (span.to - span.from) * invGamma1;
  if (t > tb) return std::pow(t - tb, 1.0 - a) * invGamma2;
  return 0.0;
}

}  // namespace interval
}  // namespace fracviz
