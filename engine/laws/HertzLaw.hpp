#pragma once
// Hertz contact with viscoelastic damping after Tsuji, Tanaka and Ishida (Powder Technol. 71 (1992)
// 239): R = k zeta^(3/2) + c zeta^(1/4) zeta'. With the damping's zeta^(1/4) the restitution
// depends on c / sqrt(m k) alone, not on the impact speed; without damping t_c ~ v0^(-1/5).
#include "engine/laws/LawCalibration.hpp"
#include "engine/laws/NormalLaw.hpp"

namespace fracviz {

class HertzLaw final : public NormalLaw {
 public:
  HertzLaw(double stiffness, double damping);  // k [N/m^(3/2)], c [N s/m^(5/4)]
  std::string name() const override { return "hertz"; }

 private:
  std::unique_ptr<NormalLawState> start(const NormalSample& atBegin, const CollisionContext& context) const override;
  double k_, c_;
};

// e depends on c / sqrt(m k) alone (Tsuji's damping): solved for it, then scaled to t_c.
LawFit fitHertz(const CalibrationTarget& target, const HeadOnTrial& trial);

}  // namespace fracviz
