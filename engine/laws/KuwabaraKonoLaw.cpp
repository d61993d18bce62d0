#include "engine/laws/KuwabaraKonoLaw.hpp"
#include "engine/core/StateArchive.hpp"

#include <algorithm>
#include <cmath>

namespace fracviz {
namespace {
class KuwabaraKonoState final : public NormalLawState {
 public:
  KuwabaraKonoState(double k, double c) : k_(k), c_(c) {}
  double force(const NormalSample& s, const StepSpan&) const override {
    const double root = std::sqrt(std::max(s.overlap, 0.0));
    return root * (k_ * s.overlap + c_ * s.rate);
  }
  void commit(const NormalSample&) override {}
  void save(StateWriter&) const override {}  // no history
  void restore(StateReader&) override {}

 private:
  double k_, c_;
};
}  // namespace

KuwabaraKonoLaw::KuwabaraKonoLaw(double stiffness, double damping) : k_(stiffness), c_(damping) {}

std::unique_ptr<NormalLawState> KuwabaraKonoLaw::start(const NormalSample&, const CollisionContext&) const {
  return std::make_unique<KuwabaraKonoState>(k_, c_);
}

}  // namespace fracviz
