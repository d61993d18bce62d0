#include "engine/laws/LinearLaw.hpp"
#include "engine/laws/MemorylessState.hpp"

namespace fracviz {

LinearLaw::LinearLaw(double stiffness, double damping, bool allowTension)
    : k_(stiffness), c_(damping), allowTension_(allowTension) {}

std::unique_ptr<NormalLawState> LinearLaw::start(const NormalSample&, const CollisionContext&) const {
  return memorylessState([k = k_, c = c_](const NormalSample& s) { return k * s.overlap + c * s.rate; });
}

}  // namespace fracviz
