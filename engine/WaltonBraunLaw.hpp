#pragma once
// Hysteretic law (Walton-Braun): loading R = k1 zeta; unloading and reloading
// R = k2 (zeta - zeta0) with zeta0 = zeta_max (1 - k1/k2), bounded by the loading line.
#include "engine/NormalLaw.hpp"

namespace fracviz {

class WaltonBraunLaw final : public NormalLaw {
 public:
  WaltonBraunLaw(double loadingStiffness, double unloadingStiffness);  // k1 <= k2
  std::unique_ptr<NormalLawState> begin(const NormalSample& atBegin) const override;
  std::string name() const override { return "walton-braun"; }

 private:
  double k1_, k2_;
};

}  // namespace fracviz
