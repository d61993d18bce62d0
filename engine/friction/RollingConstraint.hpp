#pragma once
// The rolling and static contacts' tangential force (eq37, eq371) and the friction state machine
// (eq28, eq38), as both engines use them: the engine gathers the bodies' accelerations in its own
// layout, with every held contact's force of the last step in them, and counts each body's held
// contacts; once every held force is computed, it applies each one's change.
#include "engine/core/ContactGeometry.hpp"
#include "engine/friction/Friction.hpp"

namespace fracviz {

// A body's response at the contact point: its acceleration and angular acceleration so far (every
// force on it included, the held contacts' at their last values), mass, moment of inertia, and how
// many held (rolling or static) contacts it has at this step.
struct BodyResponse {
  Vec3 acceleration = Vec3::Zero();
  Vec3 angularAcceleration = Vec3::Zero();
  double mass = 0, inertia = 0;
  int heldContacts = 1;
};

struct HeldTangential {
  Vec3 force = Vec3::Zero();  // on i, tangential, at most mu_s N
  double required = 0;        // the size of eq37's force alone, before the bound: what decides a slide
};

// eq37, eq371 for every held contact at once, in any order: each contact corrects the force it held
// at the last step (`previous`, already in both bodies' accelerations) by what cancels the slip's
// acceleration, plus what undoes the slip left over one step (what a stick inside eq47's ramp and
// the integration leave); bounded by mu_s N (beyond it the contact slides). The corrections are all
// computed from the same accelerations and applied together (Jacobi), with each body's mass and
// inertia shared out among its held contacts, so that k contacts on one body do not correct it k
// times over (mass splitting). A body with one held contact gets eq37's force exactly; with
// several, the correction left over reaches the contacts over the next steps, starting from the
// last step's forces. The undoing part is left out of `required`: it grows as the step shrinks, and
// would make the slide depend on the step.
// j: null against a wall.
inline HeldTangential holdRolling(const ContactGeometry& g, const BodyResponse& i, const BodyResponse* j,
                                  const Vec3& slip, const Vec3& previous, double timeStep, double bound) {
  Vec3 accel = i.acceleration + i.angularAcceleration.cross(g.branchI);
  double shared = i.heldContacts * (1 / i.mass + g.branchI.squaredNorm() / i.inertia);
  if (j) {
    accel -= j->acceleration + j->angularAcceleration.cross(g.branchJ);
    shared += j->heldContacts * (1 / j->mass + g.branchJ.squaredNorm() / j->inertia);
  }
  auto tangential = [&](const Vec3& v) -> Vec3 { return v - v.dot(g.normal) * g.normal; };
  const Vec3 constraint = tangential(previous) - tangential(accel) / shared;
  HeldTangential out;
  out.required = constraint.norm();
  out.force = constraint - tangential(slip) / (timeStep * shared);
  if (const double size = out.force.norm(); size > bound) out.force *= bound / size;
  return out;
}

// A collision's friction state at its begin: it slides if its slip is past eq47's ramp, else it rolls.
inline FrictionState frictionStateAtBegin(double slipSpeed, const FrictionParameters& p) {
  return slipSpeed > p.eps2 ? FrictionState::Sliding : FrictionState::Rolling;
}

// A rolling or static contact's state from here on: it slides once its constraint needs more than
// mu_s N (`bound`); else it is static while its torsion and rolling resistance hold the relative
// rotation at rest (rotationHeld), and rolls otherwise. Both apply the same loads: the switch needs
// no restart.
inline FrictionState heldFrictionState(double required, double bound, bool rotationIsHeld) {
  if (required > bound) return FrictionState::Sliding;
  return rotationIsHeld ? FrictionState::Static : FrictionState::Rolling;
}

}  // namespace fracviz
