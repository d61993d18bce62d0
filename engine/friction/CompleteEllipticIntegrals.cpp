#include "engine/friction/CompleteEllipticIntegrals.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace fracviz {

CompleteEllipticIntegrals completeEllipticIntegrals(double k) {
  const double modulus = std::abs(k);
  if (!(modulus <= 1)) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return {nan, nan};
  }
  if (modulus == 1) return {std::numeric_limits<double>::infinity(), 1.0};
  // (1 - k)(1 + k) rather than 1 - k^2: exact to rounding near k = 1, where K depends on k' alone.
  double a = 1, b = std::sqrt((1 - modulus) * (1 + modulus)), c = modulus;
  double sum = 0.5 * c * c, weight = 0.5;  // sum_n 2^(n-1) c_n^2, from n = 0
  // c_{n+1} = c_n^2 / (4 a_{n+1}): once c_n < eps a_n, the next term is below eps^2 and a_n is M to rounding.
  // At k = 1 - 1e-13 that takes 8 steps; the bound on the count is only a guard.
  constexpr double eps = std::numeric_limits<double>::epsilon();
  for (int step = 0; step < 64 && c > eps * a; ++step) {
    const double mean = 0.5 * (a + b);
    c = 0.5 * (a - b);
    b = std::sqrt(a * b);
    a = mean;
    weight *= 2;
    sum += weight * c * c;
  }
  const double K = std::numbers::pi / (2 * a);
  return {K, K * (1 - sum)};
}

}  // namespace fracviz
