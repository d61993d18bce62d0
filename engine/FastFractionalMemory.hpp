#pragma once
// The memory of the fractional operator (eq32-eq34) in constant time per step: the fast L1 idea of
// Jiang, Zhang, Zhang, Zhang, Commun. Comput. Phys. 21 (2017) 650, on non-uniform steps.
//   history = local window (exact, engine/FractionalIntervals.hpp) + older intervals (sum of exponentials).
// The window holds the committed points of the last `delta` (the kernel's lower bound): an interval
// leaves it once it ended at least delta before the newest point, so every interval in the
// accumulated part is at least delta old at any trial time and the kernel's bound holds for it.
// The older part is one accumulator per exponential, H_i = int g(tau) exp(-s_i (T - tau)) dtau over
// [t_b, T] (T the window's start), advanced exactly when an interval leaves the window; g is the
// interval's zeta' (0 < a < 1), zeta'' (1 < a < 2) or zeta (-1 < a < 0), piecewise constant or
// linear as in the exact sums. Same interface and same results as FractionalMemory to the kernel's
// relative error (SumOfExponentials::bound) times the sum of the history's absolute terms.
// Fixed size: N accumulators + windowCapacity points (docs/numerics.md, "Fast memory").
#include "engine/FractionalIntervals.hpp"
#include "engine/NormalLaw.hpp"
#include "engine/SumOfExponentials.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace fracviz {

class StateWriter;
class StateReader;

class FastFractionalMemory {
 public:
  // The window's capacity in points. More points within delta of the newest one (more than
  // windowCapacity - 1 commits in 1e-7 s) fold the oldest interval early: the bound then fails for the
  // trial points within delta of that interval's end (counted by earlyFolds()).
  static constexpr std::size_t windowCapacity = 16;

  // The conversion degrees with a completely monotone kernel t^(-alpha), 0 < alpha < 1:
  // 0 < a < 1 (alpha = a), 1 < a < 2 (alpha = a - 1, on zeta''), -1 < a < 0 (alpha = 1 + a, the
  // integral of order -a), for which the kernel's bound holds: alpha >= smallestExponent (and
  // alpha < 1 as computed). Elsewhere (-2 < a <= -1, and a within 1e-7 above 0, 1 or -1) only the
  // exact memory.
  static bool available(double order);
  // Below it SumOfExponentials::bound fails (measured: 5.3e-10 at alpha = 1e-7, 5.0e-9 at 1e-8,
  // 2.2e-5 at 1e-12), and once alpha - 1 rounds to -1 GSL cannot build the Gauss-Jacobi rule.
  static constexpr double smallestExponent = 1e-7;
  static double kernelExponent(double order);  // alpha

  // kernel: SumOfExponentials(kernelExponent(order)), shared by the law's collisions.
  FastFractionalMemory(double order, FractionalScheme scheme, const NormalSample& atBegin,
                       std::shared_ptr<const SumOfExponentials> kernel);

  void append(const NormalSample& s);
  // As FractionalMemory::evaluate.
  double evaluate(const NormalSample& s, const StepSpan& span) const;

  std::size_t size() const { return committed_; }  // committed points, as FractionalMemory::size()
  std::size_t windowSize() const { return count_; }
  std::uintmax_t earlyFolds() const { return earlyFolds_; }

  // Checkpoints: the whole fixed-size state (window, accumulators, counters), bit for bit.
  void save(StateWriter& out) const;
  void restore(StateReader& in);

 private:
  enum class Range { BelowOne, AboveOne, Integral };
  void fold();  // the window's oldest interval -> the accumulators
  double history(double t) const;  // sum_i w_i exp(-s_i (t - T)) H_i

  double a_;
  Range range_;
  FractionalScheme scheme_;
  std::shared_ptr<const SumOfExponentials> kernel_;
  double p_;                  // n - a (derivative) or beta = -a (integral)
  double invGamma1_, invGamma2_;  // as FractionalMemory
  double invGammaHistory_;    // 1/Gamma(1 - alpha): turns int g(tau) (t - tau)^-alpha into the operator
  double tb_, rateAtBegin_;   // the initial term (1 < a < 2)
  std::array<NormalSample, windowCapacity> window_{};  // window_[0].t = T, the accumulators' time
  std::size_t count_ = 0;
  std::vector<double> accumulator_;  // H_i, one per exponential (size fixed by the kernel)
  std::size_t committed_ = 0;
  std::uintmax_t earlyFolds_ = 0;
};

}  // namespace fracviz
