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
  // t_c ~ k^(-2/5) at a fixed c k^(-3/5): k scales by lambda = (t_c0 / t_c)^(5/2), c by lambda^(3/5).
  const double cScale = m / (std::sqrt(v0) * std::pow(t.collisionalTime, 1.5));
  const auto [k, c] = fitDampingThenStiffness(t, trial, law, k0, 1e-6 * cScale, 20 * cScale, 2.5,
                                              [](double lambda) { return std::pow(lambda, 0.6); }, "non-linear");
  return LawFit{"non-linear", law(k, c), {{"k", k, "kg/(s^2 m^0.5)"}, {"c", c, "kg/(s m^0.5)"}}};
}

}  // namespace fracviz
