#include "engine/friction/TorsionSlidingFunctions.hpp"

#include "engine/friction/CompleteEllipticIntegrals.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace fracviz {
namespace {
constexpr double kPi = std::numbers::pi;
// A sliding contact asks for S(lambda) and then T(lambda) (engine/friction/Friction.cpp): both need K and E
// of the same modulus, so the last pair is kept (per thread) and the second call is free.
CompleteEllipticIntegrals integrals(double k) {
  thread_local double lastModulus = std::numeric_limits<double>::quiet_NaN();
  thread_local CompleteEllipticIntegrals last;
  if (!(k == lastModulus)) {
    last = completeEllipticIntegrals(k);
    lastModulus = k;
  }
  return last;
}
// At lambda = 1 the (lambda^2 - 1) K terms are 0 * log-infinity = 0; both branches meet there.
constexpr double kAtOne = 1e-13;
}  // namespace

double slidingFraction(double lambda) {
  if (lambda < 1e-3) return lambda * (1 - lambda * lambda / 8);  // + O(lambda^5); the closed form cancels
  if (std::abs(lambda - 1) < kAtOne) return 8.0 / (3.0 * kPi);
  const double l2 = lambda * lambda;
  if (lambda < 1) {
    const auto [K, E] = integrals(lambda);
    return 4.0 / 3.0 * ((l2 + 1) * E + (l2 - 1) * K) / (kPi * lambda);
  }
  if (lambda > 100) return 1.0 - 1.0 / (8.0 * l2) - 1.0 / (64.0 * l2 * l2);  // + O(lambda^-6); the closed form cancels
  const auto [K, E] = integrals(1 / lambda);
  return 4.0 / 3.0 * ((l2 + 1) * E - (l2 - 1) * K) / kPi;
}

double torsionFraction(double lambda) {
  if (std::abs(lambda - 1) < kAtOne) return 8.0 / (9.0 * kPi);
  const double l2 = lambda * lambda;
  if (lambda < 1) {
    const auto [K, E] = integrals(lambda);
    return 4.0 / 9.0 * ((4 - 2 * l2) * E + (l2 - 1) * K) / kPi;
  }
  if (lambda > 100) return (1.0 / 4.0 + 1.0 / (48.0 * l2)) / (l2 * lambda);  // + O(lambda^-7); the closed form cancels
  const auto [K, E] = integrals(1 / lambda);
  return 4.0 / 9.0 * ((4 - 2 * l2) * E + (2 * l2 - 5 + 3 / l2) * K) / (kPi * lambda);
}

double smoothedSign(double x, double eps1, double eps2) {
  const double a = std::abs(x);
  if (a <= eps1) return 0.0;
  const double magnitude = a >= eps2 ? 1.0 : (a - eps1) / (eps2 - eps1);
  return std::copysign(magnitude, x);
}

}  // namespace fracviz
