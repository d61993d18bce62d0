#pragma once
// Per-sphere loads at a committed state, for the frame writers: the contact force and torque
// (Simulation::contactForce / contactTorque) and the number of collisions each sphere is in.
// Sized once per run; update() reuses the storage.
#include "engine/simulation/Simulation.hpp"

#include <Eigen/Core>
#include <vector>

namespace fracviz {

struct ParticleLoads {
  Eigen::Matrix3Xd force;   // column k: sphere k (N)
  Eigen::Matrix3Xd torque;  // N m
  std::vector<int> contacts;

  void update(const Simulation& world, const std::vector<ContactView>& contacts);
};

}  // namespace fracviz
