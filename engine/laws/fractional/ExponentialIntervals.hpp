#pragma once
// The exact integrals of one exponential over an interval of length D, the factors by which the
// fast memory folds an interval into its accumulators (engine/laws/fractional/FastFractionalMemory.hpp,
// engine/laws/fractional/FixedStepMemory.hpp): a density g(tau) = constant - ramp (t_l - tau) on [t_l - D, t_l]
// adds constant * decayIntegral - ramp * rampIntegral to int g(tau) exp(-s (t_l - tau)) dtau.
#include <cmath>

namespace fracviz::exponential {

// int_0^D exp(-s v) dv = (1 - e^(-sD)) / s
inline double decayIntegral(double s, double d) { return -std::expm1(-s * d) / s; }

// int_0^D v exp(-s v) dv = D^2 (1 - e^(-x)(1 + x)) / x^2, x = s D; series below x = 1e-2 (cancellation).
inline double rampIntegral(double s, double d) {
  const double x = s * d;
  double f;
  if (x < 1e-2)
    f = 0.5 - x * (1.0 / 3.0 - x * (1.0 / 8.0 - x * (1.0 / 30.0 - x / 144.0)));
  else
    f = (-std::expm1(-x) - x * std::exp(-x)) / (x * x);
  return f * d * d;
}

}  // namespace fracviz::exponential
