#pragma once
// The rolling and static contacts' tangential force (eq37, eq371) and the friction state machine
// (eq28, eq38), as both engines use them: the engine gathers the bodies' accelerations in its own
// layout and applies the force it gets back.
#include "engine/core/ContactGeometry.hpp"
#include "engine/friction/Friction.hpp"

#include <algorithm>
#include <cmath>

namespace fracviz {

// A body's response at the contact point: its acceleration and angular acceleration so far (every
// other force on it included), mass and moment of inertia.
struct BodyResponse {
  Vec3 acceleration = Vec3::Zero();
  Vec3 angularAcceleration = Vec3::Zero();
  double mass = 0, inertia = 0;
};

struct HeldTangential {
  Vec3 force = Vec3::Zero();  // on i, tangential, at most mu_s N
  double required = 0;        // its size before the mu_s N bound
};

// eq37, eq371: the force that keeps the slip's acceleration zero given every other force on both
// bodies, and undoes the slip left over one step; bounded by mu_s N (beyond it the contact slides).
// j: null against a wall.
inline HeldTangential holdRolling(const ContactGeometry& g, const BodyResponse& i, const BodyResponse* j,
                                  const Vec3& slip, double timeStep, double bound) {
  Vec3 accel = i.acceleration + i.angularAcceleration.cross(g.branchI);
  double mobility = 1 / i.mass + g.branchI.squaredNorm() / i.inertia;
  if (j) {
    accel -= j->acceleration + j->angularAcceleration.cross(g.branchJ);
    mobility += 1 / j->mass + g.branchJ.squaredNorm() / j->inertia;
  }
  const Vec3 wanted = accel + slip / timeStep;
  HeldTangential out;
  out.force = -(wanted - wanted.dot(g.normal) * g.normal) / mobility;
  out.required = out.force.norm();
  if (out.required > bound) out.force *= bound / out.required;
  return out;
}

// A collision's friction state at its begin: it slides if its slip is past eq47's ramp, else it rolls.
inline FrictionState frictionStateAtBegin(double slipSpeed, const FrictionParameters& p) {
  return slipSpeed > p.eps2 ? FrictionState::Sliding : FrictionState::Rolling;
}

// A rolling or static contact's state from here on: it slides once its constraint needs more than
// mu_s N (`bound`); else it is static while its relative rolling and spin are inside eq47's ramp,
// where the resistance fades (the two apply the same loads: the switch needs no restart), and rolls
// otherwise. relativeOmega: w_i - w_j.
inline FrictionState heldFrictionState(double required, double bound, const Vec3& relativeOmega, const Vec3& normal,
                                       double width, double effectiveRadius, const FrictionParameters& p) {
  if (required > bound) return FrictionState::Sliding;
  const double spin = relativeOmega.dot(normal);
  const double rollingSpeed = (relativeOmega - spin * normal).norm() * effectiveRadius;
  const double torsionSpeed = 0.5 * width * std::abs(spin);
  return std::max(rollingSpeed, torsionSpeed) < p.eps2 ? FrictionState::Static : FrictionState::Rolling;
}

// The effective radius of a contact for rolling: r_i r_j / (r_i + r_j), or r_i against a wall (rj = 0).
inline double rollingRadius(double ri, double rj) { return rj > 0 ? ri * rj / (ri + rj) : ri; }

}  // namespace fracviz
