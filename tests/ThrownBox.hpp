#pragma once
// 27 spheres (r = 3 mm, rho = 2500) on a loose lattice in a closed 24 mm box under gravity, thrown
// at each other with speeds up to 0.6 m/s (and, with `spin`, spins up to 200 rad/s): many
// collisions, several at once, with the walls and between spheres, ending out of id order.
#include "engine/world/World.hpp"

#include <memory>
#include <random>
#include <vector>

namespace fracviz::testing {

inline std::unique_ptr<World> thrownBox(std::shared_ptr<const NormalLaw> law, bool spin, const FrictionParameters& mu = {}) {
  const double r = 0.003, m = 4.0 / 3.0 * 3.14159265358979 * r * r * r * 2500;
  std::vector<Sphere> spheres;
  MotionState s;
  s.position.resize(3, 27);
  s.velocity.resize(3, 27);
  s.omega.setZero(3, 27);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int k = 0; k < 27; ++k) {
    spheres.push_back(Sphere::solid(k + 1, r, m));
    s.position.col(k) = Vec3(k % 3 - 1, (k / 3) % 3 - 1, k / 9 - 1) * 0.0065 + Vec3(0, 0, 0.012);
    s.velocity.col(k) = 0.6 * Vec3(unit(random), unit(random), unit(random));
    if (spin) s.omega.col(k) = 200 * Vec3(unit(random), unit(random), unit(random));
  }
  std::vector<Wall> walls;
  for (int axis = 0; axis < 3; ++axis)
    for (int side : {-1, 1}) {
      Wall w;
      w.id = static_cast<int>(walls.size()) + 1;
      w.normal = Vec3::Zero();
      w.normal[axis] = -side;
      w.point = Vec3::Zero();
      w.point[axis] = (axis == 2 ? (side > 0 ? 0.024 : 0.0) : side * 0.012);
      walls.push_back(w);
    }
  WorldSettings settings;
  settings.timeStep = 2e-6;
  settings.gravity = Vec3(0, 0, -9.81);
  return std::make_unique<World>(std::move(spheres), std::move(walls), std::move(s), Interactions{law, law, mu, mu},
                                 settings);
}

}  // namespace fracviz::testing
