#pragma once
// n^3 spheres of radius r on a jittered cubic lattice in a box of six walls, for a run under
// gravity: the settling packing of bench/dense_scene.cpp, small. Many contacts at once, sliding,
// rolling and sticking against each other and the walls.
#include "engine/contact/Interactions.hpp"
#include "engine/core/Body.hpp"
#include "engine/laws/LinearLaw.hpp"

#include <memory>
#include <numbers>
#include <random>
#include <vector>

namespace fracviz::testing {

struct Packing {
  std::vector<Sphere> spheres;
  std::vector<Wall> walls;
  MotionState state;
};

// Spheres of density 2500 spaced 2 r (1 + gap), velocities up to `jitter` per component.
inline Packing lattice(int n, double r = 1.5e-3, double gap = 1e-5, double jitter = 5e-3, unsigned seed = 7) {
  Packing p;
  const double spacing = 2 * r * (1 + gap), side = n * spacing, mass = 4.0 / 3.0 * std::numbers::pi * r * r * r * 2500;
  std::mt19937_64 random(seed);
  auto uniform = [&] { return static_cast<double>(random() >> 11) * 0x1p-52 - 1.0; };
  const int count = n * n * n;
  p.state.position.resize(3, count);
  p.state.velocity.resize(3, count);
  p.state.omega.setZero(3, count);
  int k = 0;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x, ++k) {
        p.spheres.push_back(Sphere::solid(k + 1, r, mass));
        p.state.position.col(k) = Vec3((x + 0.5) * spacing, (y + 0.5) * spacing, (z + 0.5) * spacing);
        p.state.velocity.col(k) = jitter * Vec3(uniform(), uniform(), uniform());
      }
  for (int axis = 0; axis < 3; ++axis) {
    const Vec3 normal = Vec3::Unit(axis);
    p.walls.push_back(Wall{2 * axis + 1, Vec3::Zero(), normal});
    p.walls.push_back(Wall{2 * axis + 2, side * normal, -normal});
  }
  return p;
}

// The lattice's laws (and the frictional tests' beside it): linear, k = 1e5 N/m and damping c,
// for spheres and walls; with friction, mu_s = 0.5 and mu_d = 0.4 on both.
inline Interactions linearLaws(double damping, bool friction) {
  const auto law = std::make_shared<LinearLaw>(1e5, damping, false);
  Interactions laws{law, law};
  if (friction) {
    laws.sphereFriction.staticCoefficient = 0.5;
    laws.sphereFriction.dynamicCoefficient = 0.4;
    laws.wallFriction = laws.sphereFriction;
  }
  return laws;
}

}  // namespace fracviz::testing
