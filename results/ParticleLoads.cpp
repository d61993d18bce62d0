#include "results/ParticleLoads.hpp"

#include <algorithm>

namespace fracviz {

void ParticleLoads::update(const Simulation& world, const std::vector<ContactView>& active) {
  const auto n = static_cast<Eigen::Index>(world.spheres().size());
  if (force.cols() != n) {
    force.resize(3, n);
    torque.resize(3, n);
    contacts.resize(static_cast<std::size_t>(n));
  }
  for (Eigen::Index k = 0; k < n; ++k) {
    force.col(k) = world.contactForce(static_cast<int>(k));
    torque.col(k) = world.contactTorque(static_cast<int>(k));
  }
  std::fill(contacts.begin(), contacts.end(), 0);
  for (const ContactView& c : active) {
    ++contacts[static_cast<std::size_t>(c.i)];
    if (!c.record.withWall) ++contacts[static_cast<std::size_t>(c.j)];
  }
}

}  // namespace fracviz
