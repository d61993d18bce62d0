#pragma once
// Linear spring-dashpot (Cundall-Strack): R = k zeta + c zeta'.
#include "engine/NormalLaw.hpp"

namespace fracviz {

class LinearLaw final : public NormalLaw {
 public:
  // allowTension = true: the force may become attractive and the collision ends when the overlap
  // closes (Table 1 "linear1"); false: R = max(0, ...), ending when R reaches zero ("linear2").
  LinearLaw(double stiffness, double damping, bool allowTension);
  std::unique_ptr<NormalLawState> begin(const NormalSample& atBegin) const override;
  bool allowsTension() const override { return allowTension_; }
  std::string name() const override { return "linear"; }

 private:
  double k_, c_;
  bool allowTension_;
};

}  // namespace fracviz
