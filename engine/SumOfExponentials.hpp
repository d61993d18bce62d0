#pragma once
// A sum of exponentials for the kernel t^(-alpha), 0 < alpha < 1 (the fast memory's kernel):
//   t^(-alpha) = 1/Gamma(alpha) int_0^inf exp(-t s) s^(alpha-1) ds ~ sum_i w_i exp(-s_i t),   delta <= t <= horizon,
// with relative error below `bound` (docs/numerics.md, "Fast memory"). Built as Jiang, Zhang, Zhang,
// Zhang, Commun. Comput. Phys. 21 (2017) 650: Gauss-Jacobi (weight s^(alpha-1)) on [0, 1/horizon],
// Gauss-Legendre panels above it, here in u = ln s (panels of width 2, 9 nodes each) up to
// s = 26/delta, where exp(-t s) < 5e-12 for every t >= delta. Nodes and weights from GSL.
// Built once per alpha and shared (const) by every collision of a law.
#include <cstdint>
#include <vector>

namespace fracviz {

class SumOfExponentials {
 public:
  // Defaults: delta = 1e-7 s (the exact window of the fast memory), horizon = 1e9 delta = 100 s.
  static constexpr double defaultDelta = 1e-7;
  static constexpr double defaultRange = 1e9;  // horizon / delta
  // The measured maximum relative error on [delta, horizon] is below this for every alpha in
  // (0, 1) (tests/test_fast_memory.cpp): 9.3e-10 as alpha -> 1, 6e-11 at alpha = 0.3.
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
