#include "engine/laws/WaltonBraunLaw.hpp"
#include "engine/core/StateArchive.hpp"

#include <cmath>
#include <numbers>
#include <algorithm>

namespace fracviz {
namespace {
class WaltonBraunState final : public NormalLawState {
 public:
  WaltonBraunState(double k1, double k2) : k1_(k1), k2_(k2) {}
  double force(const NormalSample& s, const StepSpan&) const override {
    const double peak = std::max(maxOverlap_, s.overlap);
    if (s.overlap >= peak) return k1_ * s.overlap;                 // loading
    const double unloadedAt = peak * (1.0 - k1_ / k2_);            // zeta0
    return std::min(k1_ * s.overlap, k2_ * (s.overlap - unloadedAt));  // unloading / reloading
  }
  void commit(const NormalSample& s) override {
    maxOverlap_ = std::max(maxOverlap_, s.overlap);
    loading_ = loading_ && s.rate > 0;
  }
  // The peak overlap (zeta' = 0) ends the loading branch.
  double branchIndicator(const NormalSample& s) const override { return loading_ ? s.rate : 1.0; }
  void save(StateWriter& out) const override {
    out.putDouble(maxOverlap_);
    out.putBool(loading_);
  }
  void restore(StateReader& in) override {
    maxOverlap_ = in.getDouble();
    loading_ = in.getBool();
  }

 private:
  double k1_, k2_;
  double maxOverlap_ = 0;
  bool loading_ = true;
};
}  // namespace

WaltonBraunLaw::WaltonBraunLaw(double loadingStiffness, double unloadingStiffness)
    : k1_(loadingStiffness), k2_(unloadingStiffness) {}

std::unique_ptr<NormalLawState> WaltonBraunLaw::start(const NormalSample&, const CollisionContext&) const {
  return std::make_unique<WaltonBraunState>(k1_, k2_);
}

LawFit fitWaltonBraun(const CalibrationTarget& t) {
  validateTarget(t);
  const double e = t.restitution;
  const double k1 = t.effectiveMass * std::pow(std::numbers::pi * (1 + e) / (2 * t.collisionalTime), 2);
  const double k2 = k1 / (e * e);
  return LawFit{"hysteretic", std::make_shared<WaltonBraunLaw>(k1, k2), {{"k1", k1, "kg/s^2"}, {"k2", k2, "kg/s^2"}}};
}

}  // namespace fracviz
