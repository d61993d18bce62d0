#pragma once
// Hysteretic law (Walton-Braun): loading R = k1 zeta; unloading and reloading
// R = k2 (zeta - zeta0) with zeta0 = zeta_max (1 - k1/k2), bounded by the loading line.
#include "engine/laws/LawCalibration.hpp"
#include "engine/laws/NormalLaw.hpp"

namespace fracviz {

class WaltonBraunLaw final : public NormalLaw {
 public:
  WaltonBraunLaw(double loadingStiffness, double unloadingStiffness);  // k1 <= k2
  std::string name() const override { return "walton-braun"; }

 private:
  std::unique_ptr<NormalLawState> start(const NormalSample& atBegin, const CollisionContext& context) const override;
  double k1_, k2_;
};

// e^2 = k1/k2 and t_c = pi/2 (sqrt(m/k1) + sqrt(m/k2)).
LawFit fitWaltonBraun(const CalibrationTarget& target);

}  // namespace fracviz
