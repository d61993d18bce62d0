#pragma once
// The local frame (xi, eta, zeta) of a contact (eq02, eq03, eq003).
#include "engine/core/Body.hpp"

#include <Eigen/Core>

namespace fracviz {

struct ContactFrame {
  Vec3 xi = Vec3::UnitX();
  Vec3 eta = Vec3::UnitY();
  Vec3 zeta = Vec3::UnitZ();  // the contact normal

  // Frame at the start of a contact. eq02 (eta = [n_y, -n_x, 0] / |n|_xy) where it is well
  // conditioned; where the normal is within ~8 degrees of the z axis, eq02 is (nearly) singular and
  // eta comes from the cross product with the global axis least aligned with the normal.
  static ContactFrame atBegin(const Vec3& normal);

  // The same contact one step later: eta is carried along by projecting it onto the new tangent
  // plane, so the frame turns continuously while the contact lasts (no jump where eq02 is singular).
  ContactFrame transported(const Vec3& normal) const;

  // Rows xi, eta, zeta: local = e * global (eq0013).
  Eigen::Matrix3d matrix() const;
};

}  // namespace fracviz
