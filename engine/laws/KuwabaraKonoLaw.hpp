#pragma once
// Non-linear viscoelastic law (Kuwabara-Kono): R = k~ zeta^(3/2) + c~ zeta^(1/2) zeta'.
#include "engine/laws/LawCalibration.hpp"
#include "engine/laws/NormalLaw.hpp"

namespace fracviz {

class KuwabaraKonoLaw final : public NormalLaw {
 public:
  KuwabaraKonoLaw(double stiffness, double damping);  // k~ [kg s^-2 m^-1/2], c~ [kg s^-1 m^-1/2]
  std::string name() const override { return "kuwabara-kono"; }

 private:
  std::unique_ptr<NormalLawState> start(const NormalSample& atBegin, const CollisionContext& context) const override;
  double k_, c_;
};

// e depends on c~ k~^(-3/5) (at fixed m, v0) only; solved for it, then scaled to t_c.
LawFit fitKuwabaraKono(const CalibrationTarget& target, const HeadOnTrial& trial);

}  // namespace fracviz
