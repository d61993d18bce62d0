#pragma once
// The fractional interaction law (eq31): R = max(0, c^a k^(1-a) D^a zeta) for zeta >= 0,
// with D^a the operator of eq32 (a > 0) or the Riemann-Liouville integral of order -a (a < 0).
#include "engine/ConversionDegreeRule.hpp"
#include "engine/FractionalMemory.hpp"
#include "engine/NormalLaw.hpp"

namespace fracviz {

class FractionalLaw final : public NormalLaw {
 public:
  // conversionDegree a in (-2, 2). a = 0: R = k zeta; a = 1: R = c zeta' (ordinary derivative).
  FractionalLaw(double stiffness, double damping, double conversionDegree,
                FractionalScheme scheme = FractionalScheme::L1);
  // a chosen per collision at its begin from the size of its cluster (Fig. 5); k and c fixed.
  FractionalLaw(double stiffness, double damping, ConversionDegreeRule rule,
                FractionalScheme scheme = FractionalScheme::L1);
  std::string name() const override { return "fractional"; }

  // K = c^a k^(1-a): the only dimensional group of m zeta'' = -K D^a zeta (PAPER_NOTES section 3).
  double coefficient() const { return coefficientFor(rule_.base); }
  double coefficientFor(double a) const;
  double conversionDegree() const { return rule_.base; }
  const ConversionDegreeRule& rule() const { return rule_; }

 private:
  std::unique_ptr<NormalLawState> start(const NormalSample& atBegin, const CollisionContext& context) const override;

  double k_, c_;
  ConversionDegreeRule rule_;
  FractionalScheme scheme_;
};

}  // namespace fracviz
