#include "engine/laws/LinearLaw.hpp"
#include "engine/core/StateArchive.hpp"

namespace fracviz {
namespace {
class LinearState final : public NormalLawState {
 public:
  LinearState(double k, double c) : k_(k), c_(c) {}
  double force(const NormalSample& s, const StepSpan&) const override { return k_ * s.overlap + c_ * s.rate; }
  void commit(const NormalSample&) override {}
  void save(StateWriter&) const override {}  // no history
  void restore(StateReader&) override {}

 private:
  double k_, c_;
};
}  // namespace

LinearLaw::LinearLaw(double stiffness, double damping, bool allowTension)
    : k_(stiffness), c_(damping), allowTension_(allowTension) {}

std::unique_ptr<NormalLawState> LinearLaw::start(const NormalSample&, const CollisionContext&) const {
  return std::make_unique<LinearState>(k_, c_);
}

}  // namespace fracviz
