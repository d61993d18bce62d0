#include "results/ContactOutput.hpp"

namespace fracviz {

ContactOutput contactOutput(const ContactView& c, const MotionState& state) {
  ContactOutput out;
  out.from = state.position.col(c.i);
  out.to = c.record.withWall ? c.geometry.point : Vec3(state.position.col(c.j));
  out.normalForce = -c.force * c.geometry.normal;
  out.tangentialForce = c.tangentialForce;
  out.frictionState = static_cast<int>(c.friction);
  out.overlap = c.geometry.overlap;
  out.collisionId = c.record.id;
  return out;
}

}  // namespace fracviz
