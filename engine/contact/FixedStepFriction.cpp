#include "engine/contact/FixedStepFriction.hpp"

#include "engine/contact/EngineArchive.hpp"

namespace fracviz {

bool stepFriction(StepFriction& f, const FrictionParameters& p, const ContactGeometry& g, const Vec3& vi,
                  const Vec3& wi, const Vec3& vj, const Vec3& wj, double R, const RotationalStop& stop,
                  TangentialLoad& load) {
  const TangentialKinematics k = tangentialKinematics(g, relativeVelocity(g, vi, wi, vj, wj), wi, wj);
  const double slip = k.slipSpeed;
  if (f.state == FrictionState::None) {  // its first step (World::begin)
    f.frame = ContactFrame::atBegin(g.normal);
    f.state = frictionStateAtBegin(slip, p);
  } else {
    f.frame = f.frame.transported(g.normal);
    if (f.state == FrictionState::Sliding && (slip <= p.eps2 || (f.slip.norm() > p.eps2 && k.slip.dot(f.slip) <= 0)))
      f.state = FrictionState::Rolling;
  }
  f.slip = k.slip;
  const Vec3 resistance = rollingResistance(p, g, f.frame, k, R, stop);  // in every state
  if (f.state == FrictionState::Sliding) {
    load = torsionSliding(p, g, f.frame, k, R);
    load.torqueI += resistance;
    load.torqueJ -= resistance;
    f.force = load.force;
    return true;
  }
  const Vec3 torque = heldTorsionTorque(p, g, k, R, stop) + resistance;
  load = TangentialLoad{f.force, g.branchI.cross(f.force) + torque, g.branchJ.cross(-f.force) - torque};
  return false;
}

Vec3 settleHeld(StepFriction& f, const FrictionParameters& p, const ContactGeometry& g, const BodyResponse& i,
                const BodyResponse* j, const Vec3& relativeOmega, double R, double timeStep) {
  const double bound = p.staticCoefficient * R;
  const HeldTangential held = holdRolling(g, i, j, f.slip, f.force, timeStep, bound);
  const Vec3 change = held.force - f.force;
  f.force = held.force;
  f.required = held.required;
  const RotationalStop stop = rotationalStop(i.inertia, j ? j->inertia : 0.0, timeStep);
  f.state = heldFrictionState(held.required, bound, rotationHeld(p, g, relativeOmega, R, stop));
  return change;
}

void putStepFriction(StateWriter& out, const StepFriction& f) {
  putFriction(out, f.state, f.frame, f.force, f.required);
  out.putVector(f.slip);
}

StepFriction getStepFriction(StateReader& in) {
  StepFriction f;
  getFriction(in, f.state, f.frame, f.force, f.required);
  f.slip = in.getVector();
  return f;
}

}  // namespace fracviz
