#pragma once
// Totals of a motion state that the tests and the outputs check: kinetic energy (translational +
// rotational), momentum, and angular momentum about the origin. Shared by World and PackingWorld.
#include "engine/core/Body.hpp"

#include <vector>

namespace fracviz {

double kineticEnergy(const std::vector<Sphere>& spheres, const MotionState& state);
Vec3 momentum(const std::vector<Sphere>& spheres, const MotionState& state);
Vec3 angularMomentum(const std::vector<Sphere>& spheres, const MotionState& state);

}  // namespace fracviz
