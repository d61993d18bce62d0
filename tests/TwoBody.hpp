#pragma once
// A head-on collision of two equal spheres (the paper's 1D two-particle problem), for the tests.
#include "engine/World.hpp"

#include <memory>

namespace fracviz::testing {

struct TwoBody {
  double effectiveMass = 7.06858e-6;  // m_eff = m / 2
  double radius = 3e-3;
  double impactSpeed = 0.5;           // relative normal velocity at t_b
  double gap = 6.15e-6;               // surface gap at t = 0: the collision begins inside a step
  double timeStep = 2e-6;
};

inline std::unique_ptr<World> makeTwoBody(const TwoBody& p, std::shared_ptr<const NormalLaw> law) {
  const double m = 2.0 * p.effectiveMass;
  std::vector<Sphere> spheres{Sphere::solid(1, p.radius, m), Sphere::solid(2, p.radius, m)};
  MotionState s;
  s.position.setZero(3, 2);
  s.velocity.setZero(3, 2);
  s.omega.setZero(3, 2);
  s.position(0, 1) = 2.0 * p.radius + p.gap;
  s.velocity(0, 0) = 0.5 * p.impactSpeed;
  s.velocity(0, 1) = -0.5 * p.impactSpeed;
  WorldSettings settings;
  settings.timeStep = p.timeStep;
  return std::make_unique<World>(std::move(spheres), std::vector<Wall>{}, std::move(s), Interactions{law, law}, settings);
}

// Runs until the first collision has ended (or `maxTime`), returns its record.
inline CollisionRecord firstCollision(World& w, double maxTime) {
  while (w.log().empty() && w.time() < maxTime) w.step();
  if (w.log().empty()) w.finish();
  return w.log().front();
}

}  // namespace fracviz::testing
