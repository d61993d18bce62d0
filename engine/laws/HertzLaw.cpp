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

LawFit fitHertz(const CalibrationTarget& t, const HeadOnTrial& trial) {
  validateTarget(t);
  const double m = t.effectiveMass;
  // Undamped Hertz, as Kuwabara-Kono's: t_c = 3.2145 (m/k)^(2/5) v0^(-1/5), an estimate to start from.
  const double k0 = m * std::pow(3.2145 / t.collisionalTime, 2.5) / std::sqrt(t.impactSpeed);
  auto law = [](double k, double c) { return std::make_shared<HertzLaw>(k, c); };
  // t_c ~ k^(-2/5) at a fixed c / sqrt(m k): k scales by lambda = (t_c0 / t_c)^(5/2), c by sqrt(lambda).
  const double cScale = std::sqrt(m * k0);
  const auto [k, c] = fitDampingThenStiffness(t, trial, law, k0, 1e-6 * cScale, 20 * cScale, 2.5,
                                              [](double lambda) { return std::sqrt(lambda); }, "hertz");
  return LawFit{"hertz", law(k, c), {{"k", k, "kg/(s^2 m^0.5)"}, {"c", c, "kg/(s m^0.25)"}}};
}

}  // namespace fracviz
