#include "engine/core/ContactFrame.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace fracviz {
namespace {
// |n|_xy below this uses the fallback basis (sin 8 deg ~ 0.14).
constexpr double kSingularXY = 0.14;

ContactFrame fromEta(const Vec3& normal, const Vec3& eta) {
  ContactFrame f;
  f.zeta = normal;
  f.eta = eta;
  f.xi = f.eta.cross(f.zeta);  // eq03
  return f;
}
}  // namespace

ContactFrame ContactFrame::atBegin(const Vec3& normal) {
  const double xy = std::hypot(normal.x(), normal.y());
  if (xy >= kSingularXY) return fromEta(normal, Vec3(normal.y(), -normal.x(), 0.0) / xy);  // eq02
  // Fallback: the global axis least aligned with the normal.
  Eigen::Index axis = 0;
  normal.cwiseAbs().minCoeff(&axis);
  const Vec3 eta = normal.cross(Vec3::Unit(axis)).normalized();
  return fromEta(normal, eta);
}

ContactFrame ContactFrame::transported(const Vec3& normal) const {
  Vec3 e = eta - eta.dot(normal) * normal;
  const double len = e.norm();
  if (len < 1e-6) return atBegin(normal);  // the normal turned by ~90 degrees in one step
  return fromEta(normal, e / len);
}

Eigen::Matrix3d ContactFrame::matrix() const {
  Eigen::Matrix3d m;
  m.row(0) = xi.transpose();
  m.row(1) = eta.transpose();
  m.row(2) = zeta.transpose();
  return m;
}

}  // namespace fracviz
