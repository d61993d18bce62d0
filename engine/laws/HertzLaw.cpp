#include "engine/laws/HertzLaw.hpp"
#include "engine/laws/MemorylessState.hpp"

#include <algorithm>
#include <cmath>

namespace fracviz {

HertzLaw::HertzLaw(double stiffness, double damping) : k_(stiffness), c_(damping) {}

std::unique_ptr<NormalLawState> HertzLaw::start(const NormalSample&, const CollisionContext&) const {
  return memorylessState([k = k_, c = c_](const NormalSample& s) {
    const double quarter = std::sqrt(std::sqrt(std::max(s.overlap, 0.0)));  // zeta^(1/4)
    return quarter * (k * quarter * quarter * quarter * quarter * quarter + c * s.rate);
  });
}

}  // namespace fracviz
