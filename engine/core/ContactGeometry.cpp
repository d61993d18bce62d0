#include "engine/core/ContactGeometry.hpp"

#include <algorithm>
#include <cmath>

namespace fracviz {

ContactGeometry sphereSphere(const Vec3& xi, double ri, const Vec3& xj, double rj) {
  const Vec3 d = xj - xi;
  return sphereSphere(xi, ri, rj, d, d.norm());
}

ContactGeometry sphereSphere(const Vec3& xi, double ri, double rj, const Vec3& d, double dist) {
  ContactGeometry g;
  g.normal = dist > 0 ? Vec3(d / dist) : Vec3::UnitZ();  // eq01
  g.overlap = ri + rj - dist;                             // eq04
  // eq12: distance from centre i to the plane of intersection, x = r_i + zeta (zeta/2 - r_j) / |x_j - x_i|
  // (identical to the lens formula (d^2 + r_i^2 - r_j^2) / 2d); eq13 is the same from j.
  const double zeta = g.overlap;
  const double toPlaneI = dist > 0 ? ri + zeta * (0.5 * zeta - rj) / dist : ri;
  const double toPlaneJ = dist - toPlaneI;
  g.width = zeta > 0 ? 2.0 * std::sqrt(std::max(0.0, ri * ri - toPlaneI * toPlaneI)) : 0.0;  // eq05
  g.point = xi + toPlaneI * g.normal;
  g.branchI = toPlaneI * g.normal;
  g.branchJ = -toPlaneJ * g.normal;
  return g;
}

ContactGeometry sphereWall(const Vec3& xi, double ri, const Wall& wall) {
  ContactGeometry g;
  const double dist = wall.distance(xi);  // |xb - x_i| where xb is the foot of the perpendicular
  g.normal = -wall.normal;                // eq19: towards the wall
  g.overlap = ri - dist;                  // eq16
  const double zeta = g.overlap;
  g.width = zeta > 0 ? 2.0 * std::sqrt(std::max(0.0, zeta * (2.0 * ri - zeta))) : 0.0;  // eq17
  // eq18 with the wall plane, r_i - zeta, in place of r_i - 5/8 zeta: where eq17's chord lies, and
  // the limit of eq12 (the sphere-sphere rule) as r_j grows without bound (docs/physics.md).
  const double branch = ri - std::max(zeta, 0.0);
  g.point = xi + branch * g.normal;
  g.branchI = branch * g.normal;
  g.branchJ = Vec3::Zero();
  return g;
}

RelativeVelocity relativeVelocity(const ContactGeometry& g, const Vec3& vi, const Vec3& wi,
                                  const Vec3& vj, const Vec3& wj) {
  RelativeVelocity u;
  u.linear = vi - vj;
  u.rotational = wi.cross(g.branchI) - wj.cross(g.branchJ);
  u.total = u.linear + u.rotational;
  u.normal = u.linear.dot(g.normal);
  return u;
}

}  // namespace fracviz
