#include "engine/core/MotionTotals.hpp"

namespace fracviz {

double kineticEnergy(const std::vector<Sphere>& spheres, const MotionState& state) {
  double e = 0;
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    e += 0.5 * spheres[k].mass * state.velocity.col(i).squaredNorm() +
         0.5 * spheres[k].inertia * state.omega.col(i).squaredNorm();
  }
  return e;
}

Vec3 momentum(const std::vector<Sphere>& spheres, const MotionState& state) {
  Vec3 p = Vec3::Zero();
  for (std::size_t k = 0; k < spheres.size(); ++k) p += spheres[k].mass * state.velocity.col(static_cast<Eigen::Index>(k));
  return p;
}

Vec3 angularMomentum(const std::vector<Sphere>& spheres, const MotionState& state) {
  Vec3 l = Vec3::Zero();
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    l += spheres[k].mass * Vec3(state.position.col(i)).cross(Vec3(state.velocity.col(i))) +
         spheres[k].inertia * Vec3(state.omega.col(i));
  }
  return l;
}

}  // namespace fracviz
