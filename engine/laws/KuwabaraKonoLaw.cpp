#include "engine/laws/KuwabaraKonoLaw.hpp"
#include "engine/laws/MemorylessState.hpp"

#include <algorithm>
#include <cmath>

namespace fracviz {

KuwabaraKonoLaw::KuwabaraKonoLaw(double stiffness, double damping) : k_(stiffness), c_(damping) {}

std::unique_ptr<NormalLawState> KuwabaraKonoLaw::start(const NormalSample&, const CollisionContext&) const {
  return memorylessState([k = k_, c = c_](const NormalSample& s) {
    const double root = std::sqrt(std::max(s.overlap, 0.0));
    return root * (k * s.overlap + c * s.rate);
  });
}

}  // namespace fracviz
