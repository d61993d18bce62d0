#include "engine/laws/LinearLaw.hpp"
#include "engine/laws/MemorylessState.hpp"

#include <cmath>
#include <numbers>

namespace fracviz {

LinearLaw::LinearLaw(double stiffness, double damping, bool allowTension)
    : k_(stiffness), c_(damping), allowTension_(allowTension) {}

std::unique_ptr<NormalLawState> LinearLaw::start(const NormalSample&, const CollisionContext&) const {
  return memorylessState([k = k_, c = c_](const NormalSample& s) { return k * s.overlap + c * s.rate; });
}

LawFit fitLinearOverlapEnd(const CalibrationTarget& t) {
  validateTarget(t);
  const double omega = std::numbers::pi / t.collisionalTime, gamma = -std::log(t.restitution) / t.collisionalTime;
  const double k = t.effectiveMass * (omega * omega + gamma * gamma), c = 2 * t.effectiveMass * gamma;
  return LawFit{"linear1", std::make_shared<LinearLaw>(k, c, true), {{"k", k, "kg/s^2"}, {"c", c, "kg/s"}}};
}

LawFit fitLinearForceEnd(const CalibrationTarget& t, const HeadOnTrial& trial) {
  validateTarget(t);
  const double m = t.effectiveMass;
  const double k0 = m * std::pow(std::numbers::pi / t.collisionalTime, 2);  // undamped estimate
  auto law = [](double k, double c) { return std::make_shared<LinearLaw>(k, c, false); };
  // e depends on the damping ratio c / (2 sqrt(m k)) only; t_c ~ sqrt(m/k) at a fixed ratio: k
  // scales by lambda = (t_c0 / t_c)^2, c by sqrt(lambda).
  const double critical = 2 * std::sqrt(m * k0);
  const auto [k, c] = fitDampingThenStiffness(t, trial, law, k0, 1e-6 * critical, 5 * critical, 2,
                                              [](double lambda) { return std::sqrt(lambda); }, "linear2");
  return LawFit{"linear2", law(k, c), {{"k", k, "kg/s^2"}, {"c", c, "kg/s"}}};
}

}  // namespace fracviz
