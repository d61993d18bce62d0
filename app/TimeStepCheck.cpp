#include "app/TimeStepCheck.hpp"

#include "engine/studies/HeadOnCollision.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

namespace fracviz {

namespace {

constexpr double kStepsPerCollision = 10;  // the documented fraction: dt <= t_c / 10

// The impact speed the check uses: twice the fastest sphere's initial speed (two spheres meeting
// head-on), or what gravity gives in 0.1 s of the run, or 0.1 m/s if nothing moves.
double impactSpeedOf(const RunSpec& run) {
  double fastest = 0;
  for (Eigen::Index i = 0; i < run.initial.velocity.cols(); ++i) fastest = std::max(fastest, run.initial.velocity.col(i).norm());
  const double fall = run.settings.gravity.norm() * std::min(run.duration, 0.1);
  const double speed = std::max(2 * fastest, fall);
  return speed > 0 ? speed : 0.1;
}

// The collisional time of a head-on collision if it ends within kStepsPerCollision of the scene's
// steps; nothing if it takes longer (resolved well enough) or never ends.
// A trial that fails (the law makes the state non-finite) throws std::runtime_error.
std::optional<double> shortCollision(HeadOn setup, std::shared_ptr<const NormalLaw> law, double step) {
  setup.timeStep = step / 20;
  setup.gap = 0.5 * setup.impactSpeed * setup.timeStep;  // contact inside the first step
  const CollisionRecord record = collideHeadOn(setup, std::move(law), (kStepsPerCollision + 1) * step);
  if (record.end == EndCriterion::Unfinished || !(record.collisionalTime() < kStepsPerCollision * step)) return {};
  return record.collisionalTime();
}

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", x);
  return text;
}

struct ShortCollision {
  double collisionalTime;
  std::string who;  // "its lightest pair (m_eff = 7.07e-06 kg"
};

// The shorter of the too-short head-on collisions of the run's lightest pair (m_eff = m1 m2 /
// (m1 + m2)) and lightest sphere on a wall (m_eff = m), if either is.
std::optional<ShortCollision> shortestCollision(const RunSpec& run, double speed) {
  std::vector<const Sphere*> byMass;
  for (const Sphere& s : run.spheres) byMass.push_back(&s);
  std::sort(byMass.begin(), byMass.end(), [](const Sphere* a, const Sphere* b) { return a->mass < b->mass; });
  const double step = run.settings.timeStep;
  std::optional<ShortCollision> shortest;
  if (byMass.size() >= 2 && run.laws.spheres) {
    const double m1 = byMass[0]->mass, m2 = byMass[1]->mass;
    const HeadOn pair{m1 * m2 / (m1 + m2), speed, false, std::min(byMass[0]->radius, byMass[1]->radius)};
    if (const auto tc = shortCollision(pair, run.laws.spheres, step))
      shortest = ShortCollision{*tc, "its lightest pair (m_eff = " + number(pair.effectiveMass) + " kg"};
  }
  if (!byMass.empty() && !run.walls.empty() && run.laws.walls) {
    const HeadOn wall{byMass[0]->mass, speed, true, byMass[0]->radius};
    if (const auto tc = shortCollision(wall, run.laws.walls, step); tc && (!shortest || *tc < shortest->collisionalTime))
      shortest = ShortCollision{*tc, "its lightest sphere on a wall (m = " + number(wall.effectiveMass) + " kg"};
  }
  return shortest;
}

}  // namespace

std::vector<std::string> timeStepWarnings(const SceneSpec& scene) {
  std::vector<std::string> warnings;
  for (const RunSpec& run : scene.runs) {
    const double speed = impactSpeedOf(run);
    std::optional<ShortCollision> shortest;
    try {
      shortest = shortestCollision(run, speed);
    } catch (const std::exception& e) {  // the run itself will fail the same way, and say where
      warnings.push_back("variant " + run.name + ": a trial head-on collision at a twentieth of time.step failed (" +
                         e.what() + ")");
      continue;
    }
    if (shortest)
      warnings.push_back("variant " + run.name + ": time.step " + number(run.settings.timeStep) +
                         " s is more than 1/10 of the collisional time " + number(shortest->collisionalTime) + " s of " +
                         shortest->who + " at " + number(speed) + " m/s); the collision is resolved by fewer than 10 steps");
  }
  return warnings;
}

}  // namespace fracviz
