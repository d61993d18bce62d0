#pragma once
// The memory of the fractional operator over one collision's own step history (eq32-eq34),
// evaluated with the discrete sums eq45 (derivative) and eq46 (integral) on non-uniform steps.
// Exact sums: O(history) per evaluation. engine/laws/fractional/FastFractionalMemory.hpp is the fast approximation
// behind the same interface (the scene's `memory` key).
#include "engine/laws/fractional/FractionalIntervals.hpp"
#include "engine/laws/NormalLaw.hpp"

#include <vector>

namespace fracviz {

class StateWriter;
class StateReader;

class FractionalMemory {
 public:
  // order a, non-integer, -2 < a < 2, a != 0, 1.
  FractionalMemory(double order, FractionalScheme scheme, const NormalSample& atBegin);

  void append(const NormalSample& s);

  // For 0 < a < 2: the operator of eq32 (initial-condition terms + Caputo derivative eq33);
  // for a < 0: the Riemann-Liouville integral of order -a (eq34). At the trial point `s`
  // (s.t >= the last committed time), the history completed by s.
  // For 1 < a < 2 the initial term zeta'(t_b) (t - t_b)^(1-a) / Gamma(2-a) is singular at t_b;
  // it is replaced by its exact mean over `span`, so every step receives that term's exact impulse.
  double evaluate(const NormalSample& s, const StepSpan& span) const;

  std::size_t size() const { return t_.size(); }

  // Checkpoints: the history points (t, zeta, zeta'); restore() replaces this memory's history.
  void save(StateWriter& out) const;
  void restore(StateReader& in);

 private:
  double derivativeBelowOne(const NormalSample& s) const;   // 0 < a < 1
  double derivativeAboveOne(const NormalSample& s, const StepSpan& span) const;  // 1 < a < 2
  double integral(const NormalSample& s) const;             // a < 0
  // Calls onInterval(start, end) for every history interval of positive length, the last one
  // ending at the trial point s.
  template <class OnInterval>
  void forEachInterval(const NormalSample& s, OnInterval onInterval) const;

  double a_;
  FractionalScheme scheme_;
  double invGamma1_;  // 1 / Gamma(n - a + 1) for the derivative, 1 / Gamma(beta + 1) for the integral
  double invGamma2_;  // 1 / Gamma(2 - a) (initial term, 1 < a < 2) or 1 / Gamma(beta + 2) (integral)
  std::vector<double> t_, z_, rate_;
};

}  // namespace fracviz
