#pragma once
// Geometry of one contact as a pure function of the two bodies (docs/physics.md, "Geometry of a contact").
#include "engine/core/Body.hpp"

namespace fracviz {

struct ContactGeometry {
  double overlap = 0;        // eq04 / eq16: positive = the bodies interpenetrate
  double width = 0;          // eq05 / eq17: diameter of the contact disc (0 when apart)
  Vec3 normal = Vec3::UnitZ();  // eq01 / eq19: unit vector from centre i towards j (or the wall foot xb)
  Vec3 point = Vec3::Zero();    // contact point C: eq12/eq13 (plane of intersection), eq18 for walls
  Vec3 branchI = Vec3::Zero();  // C - x_i
  Vec3 branchJ = Vec3::Zero();  // C - x_j (zero for a wall)
};

// Sphere i against sphere j. The contact point lies on the plane of intersection of the two
// spheres (eq12/eq13), not at eq06's r_j - zeta: see docs/physics.md.
ContactGeometry sphereSphere(const Vec3& xi, double ri, const Vec3& xj, double rj);
// The same from the centres' separation d = x_j - x_i and its length |d|, for an engine that has
// them already: the same bits, without a second square root.
ContactGeometry sphereSphere(const Vec3& xi, double ri, double rj, const Vec3& d, double dist);

// Sphere against an infinite plane wall (eq16-eq20): contact point on the wall plane, r_i - zeta along the normal.
ContactGeometry sphereWall(const Vec3& xi, double ri, const Wall& wall);

// Relative velocity of i with respect to j at the contact point (eq10 with the physical sign of
// the branch vectors): u = (v_i + w_i x (C - x_i)) - (v_j + w_j x (C - x_j)).
// Any common rigid motion of the pair gives u = 0. normal part u.n > 0 means approaching.
struct RelativeVelocity {
  Vec3 total = Vec3::Zero();
  Vec3 linear = Vec3::Zero();      // v_i - v_j                          (u_lin)
  Vec3 rotational = Vec3::Zero();  // w_i x s_i - w_j x s_j              (u_rot)
  double normal = 0;               // u_lin . n = d(overlap)/dt          (u_zeta^lin)
};
RelativeVelocity relativeVelocity(const ContactGeometry& g, const Vec3& vi, const Vec3& wi,
                                  const Vec3& vj, const Vec3& wj);

}  // namespace fracviz
