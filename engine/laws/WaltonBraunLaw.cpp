#include "engine/laws/WaltonBraunLaw.hpp"
#include "engine/core/StateArchive.hpp"

#include <cmath>
#include <numbers>
#include <algorithm>

namespace fracviz {
namespace {
// Works on the pair's overlap from first contact, zeta = sample + reference, so that a re-contact
// goes on from the plastic state the pair's last collision left: that collision ended by eq25 at
// zeta0 = zeta_max (1 - k1/k2), its residual overlap and this one's reference, so the peak it
// reached is zeta0 k2 / (k2 - k1). The reload then follows k2 up to that peak and k1 beyond it.
class WaltonBraunState final : public NormalLawState {
 public:
  WaltonBraunState(double k1, double k2, double reference)
      : k1_(k1), k2_(k2), reference_(reference), peak_(k2 > k1 ? reference * k2 / (k2 - k1) : reference),
        onLoadingLine_(peak_ <= reference) {}
  double force(const NormalSample& s, const StepSpan&) const override {
    const double zeta = s.overlap + reference_;
    const double peak = std::max(peak_, zeta);
    if (zeta >= peak) return k1_ * zeta;                       // loading
    const double unloadedAt = peak * (1.0 - k1_ / k2_);        // zeta0
    return std::min(k1_ * zeta, k2_ * (zeta - unloadedAt));    // unloading / reloading
  }
  void commit(const NormalSample& s) override {
    const double zeta = s.overlap + reference_;
    if (onLoadingLine_) {
      if (s.rate <= 0) onLoadingLine_ = false;  // turned at the peak
    } else if (s.rate > 0 && zeta >= peak_) {
      onLoadingLine_ = true;  // a reload met the loading line
    }
    peak_ = std::max(peak_, zeta);
  }
  // Where the slope jumps: at the turn on the loading line (zeta' = 0), and where a reload on k2
  // meets it (zeta = peak).
  double branchIndicator(const NormalSample& s) const override {
    return onLoadingLine_ ? s.rate : peak_ - (s.overlap + reference_);
  }
  void save(StateWriter& out) const override {
    out.putDouble(peak_ - reference_);  // from the collision's reference, as the samples are
    out.putBool(onLoadingLine_);
  }
  void restore(StateReader& in) override {
    peak_ = in.getDouble() + reference_;
    onLoadingLine_ = in.getBool();
  }

 private:
  double k1_, k2_, reference_;
  double peak_;          // the largest overlap of the pair since it last separated
  bool onLoadingLine_;   // on R = k1 zeta, going up
};
}  // namespace

WaltonBraunLaw::WaltonBraunLaw(double loadingStiffness, double unloadingStiffness)
    : k1_(loadingStiffness), k2_(unloadingStiffness) {}

std::unique_ptr<NormalLawState> WaltonBraunLaw::start(const NormalSample&, const CollisionContext& context) const {
  return std::make_unique<WaltonBraunState>(k1_, k2_, context.referenceOverlap);
}

LawFit fitWaltonBraun(const CalibrationTarget& t) {
  validateTarget(t);
  const double e = t.restitution;
  const double k1 = t.effectiveMass * std::pow(std::numbers::pi * (1 + e) / (2 * t.collisionalTime), 2);
  const double k2 = k1 / (e * e);
  return LawFit{"hysteretic", std::make_shared<WaltonBraunLaw>(k1, k2), {{"k1", k1, "kg/s^2"}, {"k2", k2, "kg/s^2"}}};
}

}  // namespace fracviz
