#pragma once
// The paper's two-body experiment in this engine: a head-on collision of two equal spheres (or of
// a sphere with a wall, the wall having infinite mass) at a given impact speed. Calibration and
// the tests measure a law's collisional time and restitution with it.
#include "engine/contact/CollisionRecord.hpp"
#include "engine/laws/NormalLaw.hpp"
#include "engine/world/World.hpp"

#include <memory>

namespace fracviz {

struct HeadOn {
  double effectiveMass = 7.06858e-6;  // m_eff: m/2 for two equal spheres, m for a sphere and a wall
  double impactSpeed = 0.5;           // normal relative velocity at t_b
  bool withWall = false;
  double radius = 3e-3;
  double gap = 6.15e-6;               // surface gap at t = 0 (the collision begins inside a step)
  double timeStep = 2e-6;
};

// The world of the experiment, at t = 0.
std::unique_ptr<World> headOnWorld(const HeadOn& setup, std::shared_ptr<const NormalLaw> law);

// Runs the experiment until its first collision has ended, or until `maxTime` (the record is then
// `unfinished`; with no begin either, t_b NaN, if the bodies have not touched by then).
CollisionRecord collideHeadOn(const HeadOn& setup, std::shared_ptr<const NormalLaw> law, double maxTime);

}  // namespace fracviz
