#pragma once
// Linear spring-dashpot (Cundall-Strack): R = k zeta + c zeta'.
#include "engine/laws/LawCalibration.hpp"
#include "engine/laws/NormalLaw.hpp"

namespace fracviz {

class LinearLaw final : public NormalLaw {
 public:
  // allowTension = true: the force may become attractive and the collision ends when the overlap
  // closes (Table 1 "linear1"); false: R = max(0, ...), ending when R reaches zero ("linear2").
  LinearLaw(double stiffness, double damping, bool allowTension);
  bool allowsTension() const override { return allowTension_; }
  std::string name() const override { return "linear"; }
  std::optional<LinearForm> linearForm() const override { return LinearForm{k_, c_}; }

 private:
  std::unique_ptr<NormalLawState> start(const NormalSample& atBegin, const CollisionContext& context) const override;
  double k_, c_;
  bool allowTension_;
};

// linear1: with tension, ending at zero overlap: the closed form k = m (omega_d^2 + gamma^2),
// c = 2 m gamma with omega_d = pi / t_c, gamma = -ln(e) / t_c.
LawFit fitLinearOverlapEnd(const CalibrationTarget& target);
// linear2: R = max(0, k zeta + c zeta'), ending at zero force: e depends on the damping ratio only;
// solved for it, then k, c scaled to t_c.
LawFit fitLinearForceEnd(const CalibrationTarget& target, const HeadOnTrial& trial);

}  // namespace fracviz
