#include "engine/studies/HeadOnCollision.hpp"

namespace fracviz {

std::unique_ptr<World> headOnWorld(const HeadOn& p, std::shared_ptr<const NormalLaw> law) {
  WorldSettings settings;
  settings.timeStep = p.timeStep;
  const int n = p.withWall ? 1 : 2;
  const double mass = p.withWall ? p.effectiveMass : 2.0 * p.effectiveMass;
  std::vector<Sphere> spheres;
  for (int k = 0; k < n; ++k) spheres.push_back(Sphere::solid(k + 1, p.radius, mass));
  MotionState s;
  s.position.setZero(3, n);
  s.velocity.setZero(3, n);
  s.omega.setZero(3, n);
  std::vector<Wall> walls;
  if (p.withWall) {  // the sphere falls onto the plane z = 0
    s.position(2, 0) = p.radius + p.gap;
    s.velocity(2, 0) = -p.impactSpeed;
    walls.push_back(Wall{});
  } else {           // two spheres approach along x, each at half the impact speed
    s.position(0, 1) = 2.0 * p.radius + p.gap;
    s.velocity(0, 0) = 0.5 * p.impactSpeed;
    s.velocity(0, 1) = -0.5 * p.impactSpeed;
  }
  return std::make_unique<World>(std::move(spheres), std::move(walls), std::move(s), Interactions{law, law}, settings);
}

CollisionRecord collideHeadOn(const HeadOn& p, std::shared_ptr<const NormalLaw> law, double maxTime) {
  auto world = headOnWorld(p, std::move(law));
  while (world->log().empty() && world->time() < maxTime) world->step();
  if (world->log().empty()) world->finish();
  // No collision began before maxTime (a step so small that the gap does not close in time): an
  // unfinished record with no begin, which the callers treat as a collision that did not end.
  if (world->log().empty()) return CollisionRecord{};
  return world->log().front();
}

}  // namespace fracviz
