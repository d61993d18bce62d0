#pragma once
// A sum of exponentials for the kernel t^(-alpha), 0 < alpha < 1 (the fast memory's kernel):
//   t^(-alpha) = 1/Gamma(alpha) int exp(-t e^u + alpha u) du ~ sum_i w_i exp(-s_i t),   delta <= t <= horizon,
// with relative error below `bound` (docs/numerics.md, "Fast memory"). The integral over u = ln s
// by the trapezoidal rule (step 0.4; the integrand is analytic in |Im u| < pi/2, so the error falls
// as exp(-pi^2/step)) from s = 28/delta down; the nodes below s = 1/horizon, where exp(-t s) is
// nearly a polynomial in s for every t <= horizon, replaced by the 6-node Gauss rule of their
// discrete measure (in the spirit of Beylkin and Monzon, Appl. Comput. Harmon. Anal. 28 (2010) 131,
// and McLean's exponential sums for t^-beta, 2018). That sum is then cut down by balanced truncation
// to the fewest exponentials whose measured error stays below 0.8 of the bound (docs/numerics.md, "Fast
// memory"). The count grows with ln(horizon / delta): 57-59 exponentials for the default range 1e9,
// 27-29 for 1e4, 20-23 for 1e3 (the trapezoidal sum's: 67, 38, 32).
// Built once per (alpha, delta, horizon) and shared (const) by every collision of a law.
#include <cstdint>
#include <vector>

namespace fracviz {

class SumOfExponentials {
 public:
  // Defaults: delta = 1e-7 s (the exact window of the fast memory), horizon = 1e9 delta = 100 s.
  static constexpr double defaultDelta = 1e-7;
  static constexpr double defaultRange = 1e9;  // horizon / delta
  // The measured maximum relative error on [delta, horizon] is below this for every alpha in
  // [1e-7, 1) and range up to 1e9 (tests/test_fast_memory.cpp): at most 7.0e-10 after the truncation
  // (3.8e-10 for the trapezoidal sum, as alpha -> 1).
  static constexpr double bound = 1e-9;

  explicit SumOfExponentials(double alpha, double delta = defaultDelta, double horizon = defaultDelta * defaultRange);

  double alpha() const { return alpha_; }
  double delta() const { return delta_; }
  double horizon() const { return horizon_; }
  std::size_t size() const { return rate_.size(); }
  const std::vector<double>& rates() const { return rate_; }      // s_i [1/s]
  const std::vector<double>& weights() const { return weight_; }  // w_i [s^-alpha]

  // sum_i w_i exp(-s_i t) ~ t^(-alpha) for delta <= t <= horizon.
  double operator()(double t) const;

  // Unique per built kernel (never reused in a process): a key for caches of values derived from it.
  std::uint64_t id() const { return id_; }

 private:
  std::uint64_t id_;
  double alpha_, delta_, horizon_;
  std::vector<double> rate_, weight_;
};

}  // namespace fracviz
