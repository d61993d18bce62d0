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

LawFit fitKuwabaraKono(const CalibrationTarget& t, const HeadOnTrial& trial) {
  validateTarget(t);
  const double m = t.effectiveMass, v0 = t.impactSpeed;
  // Undamped Hertz: t_c = 3.2145 (m/k)^(2/5) v0^(-1/5).
  const double k0 = m * std::pow(3.2145 / t.collisionalTime, 2.5) / std::sqrt(v0);
  auto law = [](double k, double c) { return std::make_shared<KuwabaraKonoLaw>(k, c); };
  // Time scale T ~ (m / (k sqrt v0))^(2/5); e depends on c v0^(1/2) T^(3/2) / m ~ c k^(-3/5) only.
  const double cScale = m / (std::sqrt(v0) * std::pow(t.collisionalTime, 1.5));
  const double c0 = solveRestitution([&](double c) { return trial(law(k0, c)).restitution; }, t.restitution,
                                     1e-6 * cScale, 20 * cScale, "non-linear", "the damping c");
  const double lambda = std::pow(trial(law(k0, c0)).collisionalTime / t.collisionalTime, 2.5);
  const double k = lambda * k0, c = std::pow(lambda, 0.6) * c0;
  return LawFit{"non-linear", law(k, c), {{"k", k, "kg/(s^2 m^0.5)"}, {"c", c, "kg/(s m^0.5)"}}};
}

}  // namespace fracviz
