#pragma once
// A frictional contact stepped at a fixed step, as the packing engine and the LAMMPS styles step
// it (World has its own, located inside the step): its friction state from step to step, its
// tangential loads at each step, and what the held contacts' pass settles (holdRolling).
#include "engine/core/ContactFrame.hpp"
#include "engine/core/ContactGeometry.hpp"
#include "engine/core/StateArchive.hpp"
#include "engine/friction/Friction.hpp"
#include "engine/friction/RollingConstraint.hpp"

namespace fracviz {

// A collision's friction at the last step (World's ActiveCollision has the same).
struct StepFriction {
  FrictionState state = FrictionState::None;  // None: no collision yet (set at its first step)
  ContactFrame frame;         // eq02 at the begin, then carried along (eq36 per component, the outputs)
  Vec3 force = Vec3::Zero();  // the tangential force on the first body
  Vec3 slip = Vec3::Zero();   // the contact point's tangential relative velocity
  double required = 0;        // rolling, static: the constraint force before the mu_s N bound
};

// The tangential loads at the normal force R > 0: torsion-sliding (eq36, eq41, eq42) while it
// slides; else eq40's torsion and eq44's resistance, with the tangential force of the last step
// until the held contacts' pass corrects it (settleHeld): returns false. A slip inside eq47's
// ramp, or one that reversed since the last step, rolls from this step on (World locates that
// inside the step: its Stick event). j's velocities are zero for a wall.
bool stepFriction(StepFriction& f, const FrictionParameters& p, const ContactGeometry& g, const Vec3& vi,
                  const Vec3& wi, const Vec3& vj, const Vec3& wj, double R, const RotationalStop& stop,
                  TangentialLoad& load);

// A held contact in the held contacts' pass: its force (holdRolling from the bodies' responses,
// bounded by mu_s N) and its state for the next step. Returns the change of its force since
// stepFriction applied it, for the engine to apply. j: null against a wall; relativeOmega: w_i - w_j
// (w_i against a wall).
Vec3 settleHeld(StepFriction& f, const FrictionParameters& p, const ContactGeometry& g, const BodyResponse& i,
                const BodyResponse* j, const Vec3& relativeOmega, double R, double timeStep);

void putStepFriction(StateWriter& out, const StepFriction& f);
StepFriction getStepFriction(StateReader& in);

}  // namespace fracviz
