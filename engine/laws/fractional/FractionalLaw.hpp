#pragma once
// The fractional interaction law (eq31): R = max(0, c^a k^(1-a) D^a zeta) for zeta >= 0,
// with D^a the operator of eq32 (a > 0) or the Riemann-Liouville integral of order -a (a < 0).
#include "engine/laws/fractional/ConversionDegreeRule.hpp"
#include "engine/laws/fractional/FastFractionalMemory.hpp"
#include "engine/laws/fractional/FractionalMemory.hpp"
#include "engine/laws/LawCalibration.hpp"
#include "engine/laws/NormalLaw.hpp"
#include "engine/laws/fractional/SumOfExponentials.hpp"

#include <map>
#include <mutex>

namespace fracviz {

// Which memory each collision keeps (docs/numerics.md, "Fast memory"; scene key `memory`):
//   FastWhereAvailable: FastFractionalMemory where its bound holds (-1 < a < 2), else the exact sums.
//                       The default.
//   Exact:              FractionalMemory (the exact sums, O(history) per evaluation).
//   Fast:               as FastWhereAvailable, but the law's a must allow it (else invalid_argument).
enum class FractionalMemoryChoice { FastWhereAvailable, Exact, Fast };

class FractionalLaw final : public NormalLaw {
 public:
  // The longest age the fast memory's kernel is accurate for, and the default: 100 s.
  static constexpr double longestHorizon = SumOfExponentials::defaultDelta * SumOfExponentials::defaultRange;

  // conversionDegree a in (-2, 2). a = 0: R = k zeta; a = 1: R = c zeta' (ordinary derivative).
  // horizon: no collision will be older than this (a run's duration: the scene loader passes it);
  // the fast memory's kernel is built for ages up to it (at most longestHorizon), and a shorter
  // horizon needs fewer exponentials (SumOfExponentials).
  FractionalLaw(double stiffness, double damping, double conversionDegree,
                FractionalScheme scheme = FractionalScheme::L1,
                FractionalMemoryChoice memory = FractionalMemoryChoice::FastWhereAvailable,
                double horizon = longestHorizon);
  // a chosen per collision at its begin from the size of its cluster (Fig. 5); k and c fixed.
  // With a rule, a collision whose a has no fast memory (a <= -1) keeps the exact sums.
  FractionalLaw(double stiffness, double damping, ConversionDegreeRule rule,
                FractionalScheme scheme = FractionalScheme::L1,
                FractionalMemoryChoice memory = FractionalMemoryChoice::FastWhereAvailable,
                double horizon = longestHorizon);
  std::string name() const override { return "fractional"; }
  // The fast memory on the engine's step, where its constants fit that step (FixedStepMemory::fits).
  std::optional<FixedStepForm> fixedStepForm(double step) const override;

  // K = c^a k^(1-a): the only dimensional group of m zeta'' = -K D^a zeta (docs/physics.md, "Normal force laws").
  double coefficient() const { return coefficientFor(rule_.base); }
  double coefficientFor(double a) const;
  double conversionDegree() const { return rule_.base; }
  const ConversionDegreeRule& rule() const { return rule_; }
  FractionalMemoryChoice memory() const { return memory_; }
  // The kernel's horizon: the one asked for, within [10 delta, longestHorizon].
  double horizon() const { return horizon_; }
  // True if a collision with conversion degree a keeps the fast memory.
  bool usesFastMemory(double a) const;
  // True if memory Fast may be asked for with conversion degree a: where the fast memory is
  // available, and at a = 0 and 1, which keep no memory.
  static bool fastMemoryAllowed(double a);
  // The sum of exponentials for a (built once per kernel exponent, shared by the collisions), or null.
  std::shared_ptr<const SumOfExponentials> kernelFor(double a) const;
  // The fast memory's constants for a (built once per a, shared by the collisions), or null.
  std::shared_ptr<const FastFractionalMemory::Constants> constantsFor(double a) const;

 private:
  std::unique_ptr<NormalLawState> start(const NormalSample& atBegin, const CollisionContext& context) const override;

  double k_, c_;
  ConversionDegreeRule rule_;
  FractionalScheme scheme_;
  FractionalMemoryChoice memory_;
  double horizon_;
  struct KernelCache {  // collisions of a rule-based law may have several a
    std::mutex mutex;
    std::map<double, std::shared_ptr<const SumOfExponentials>> byExponent;
    std::map<double, std::shared_ptr<const FastFractionalMemory::Constants>> byDegree;
  };
  std::shared_ptr<KernelCache> kernels_ = std::make_shared<KernelCache>();
  std::shared_ptr<const FastFractionalMemory::Constants> baseConstants_;  // constantsFor(rule_.base), or null
};

// e depends on a alone, solved for a; then c from t_c for the given stiffness k.
LawFit fitFractional(const CalibrationTarget& target, const HeadOnTrial& trial, double stiffness);
// With a given conversion degree: c from t_c only; the restitution is then e(a) (the target's is not used).
LawFit fitFractionalDamping(const CalibrationTarget& target, const HeadOnTrial& trial, double stiffness,
                            double conversionDegree);

}  // namespace fracviz
