#include "engine/laws/HertzLaw.hpp"

#include <algorithm>
#include <cmath>

namespace fracviz {
namespace {
class HertzState final : public NormalLawState {
 public:
  HertzState(double k, double c) : k_(k), c_(c) {}
  double force(const NormalSample& s, const StepSpan&) const override {
    const double quarter = std::sqrt(std::sqrt(std::max(s.overlap, 0.0)));  // zeta^(1/4)
    return quarter * (k_ * quarter * quarter * quarter * quarter * quarter + c_ * s.rate);
  }
  void commit(const NormalSample&) override {}
  void save(StateWriter&) const override {}  // no history
  void restore(StateReader&) override {}

 private:
  double k_, c_;
};
}  // namespace

HertzLaw::HertzLaw(double stiffness, double damping) : k_(stiffness), c_(damping) {}

std::unique_ptr<NormalLawState> HertzLaw::start(const NormalSample&, const CollisionContext&) const {
  return std::make_unique<HertzState>(k_, c_);
}

}  // namespace fracviz
