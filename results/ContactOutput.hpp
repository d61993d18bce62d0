#pragma once
// A collision in progress as the contact outputs give it (contacts_NNNNNN.vtp and run.h5's
// /frames/contacts, docs/output-format.md): computed once here so that the two files hold the same
// vectors with the same signs.
#include "engine/simulation/Simulation.hpp"

namespace fracviz {

struct ContactOutput {
  Vec3 from = Vec3::Zero();  // the line drawn for it: from the first sphere's centre
  Vec3 to = Vec3::Zero();    // to the second's, or for a wall to the contact point on the wall
  Vec3 normalForce = Vec3::Zero();      // on the first body, -R n (eq30), n from the first body to the second
  Vec3 tangentialForce = Vec3::Zero();  // the friction force on the first body
  int frictionState = 0;  // FrictionState: 0 none, 1 static, 2 rolling, 3 sliding
  double overlap = 0;
  int collisionId = 0;    // 0 where the engine numbers a collision when it ends
};

// `contact` at the committed state `state` (whose positions its indices refer to).
ContactOutput contactOutput(const ContactView& contact, const MotionState& state);

}  // namespace fracviz
