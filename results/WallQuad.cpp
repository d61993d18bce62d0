#include "results/WallQuad.hpp"

#include <algorithm>
#include <limits>

namespace fracviz {

Box frameBox(const Eigen::Matrix3Xd& positions, const std::vector<Sphere>& spheres, const std::vector<Wall>& walls) {
  const double inf = std::numeric_limits<double>::infinity();
  Box box{Vec3::Constant(inf), Vec3::Constant(-inf)};
  double largest = 0;
  for (std::size_t k = 0; k < spheres.size(); ++k) {
    const Vec3 x = positions.col(static_cast<Eigen::Index>(k));
    const double r = spheres[k].radius;
    box.low = box.low.cwiseMin(x - Vec3::Constant(r));
    box.high = box.high.cwiseMax(x + Vec3::Constant(r));
    largest = std::max(largest, r);
  }
  for (const Wall& w : walls) {
    box.low = box.low.cwiseMin(w.point);
    box.high = box.high.cwiseMax(w.point);
  }
  if (!(box.low.array() <= box.high.array()).all()) return Box{Vec3::Zero(), Vec3::Zero()};  // nothing at all
  const double pad = std::max(0.1 * (box.high - box.low).norm(), largest);
  box.low -= Vec3::Constant(pad);
  box.high += Vec3::Constant(pad);
  return box;
}

std::array<Vec3, 4> wallQuad(const Wall& wall, const Box& box) {
  const Vec3& n = wall.normal;
  Eigen::Index axis = 0;
  n.cwiseAbs().minCoeff(&axis);  // the global axis least aligned with the normal
  const Vec3 u = n.cross(Vec3::Unit(axis)).normalized();
  const Vec3 v = n.cross(u);  // u x v = n
  const Vec3 centre = 0.5 * (box.low + box.high);
  const Vec3 origin = centre - (centre - wall.point).dot(n) * n;
  const double inf = std::numeric_limits<double>::infinity();
  double u0 = inf, u1 = -inf, v0 = inf, v1 = -inf;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 c((corner & 1) ? box.high.x() : box.low.x(), (corner & 2) ? box.high.y() : box.low.y(),
                 (corner & 4) ? box.high.z() : box.low.z());
    const double a = (c - origin).dot(u), b = (c - origin).dot(v);
    u0 = std::min(u0, a);
    u1 = std::max(u1, a);
    v0 = std::min(v0, b);
    v1 = std::max(v1, b);
  }
  return {origin + u0 * u + v0 * v, origin + u1 * u + v0 * v, origin + u1 * u + v1 * v, origin + u0 * u + v1 * v};
}

}  // namespace fracviz
