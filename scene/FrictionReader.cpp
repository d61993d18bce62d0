#include "scene/FrictionReader.hpp"

#include "engine/core/NumberText.hpp"

namespace fracviz {

FrictionParameters parseFriction(JsonReader r) {
  r.expectObject();
  FrictionParameters p;
  p.staticCoefficient = r.required("staticCoefficient").inInterval(0.0, false, 10.0, true);
  p.dynamicCoefficient = p.staticCoefficient;
  if (const auto d = r.optional("dynamicCoefficient")) {
    p.dynamicCoefficient = d->nonNegative();
    if (p.dynamicCoefficient > p.staticCoefficient)
      d->fail("must be <= staticCoefficient (" + formatNumber(p.staticCoefficient) + ")");
  }
  if (const auto a = r.optional("velocityDecay")) p.velocityDecay = a->nonNegative();
  if (const auto e = r.optional("eps1")) p.eps1 = e->nonNegative();
  if (const auto e = r.optional("eps2")) {
    p.eps2 = e->number();
    if (!(p.eps2 > p.eps1)) e->fail("must be > eps1 (" + formatNumber(p.eps1) + ")");
  } else if (!(p.eps2 > p.eps1)) {
    r.failWith("eps1 (" + formatNumber(p.eps1) + ") must be below eps2 (" + formatNumber(p.eps2) + ")");
  }
  if (const auto d = r.optional("direction"))
    p.direction = d->oneOf({"vector", "per-component"}) == 0 ? FrictionDirection::Vector : FrictionDirection::PerComponent;
  if (const auto lever = r.optional("rollingLever")) p.rollingLever = lever->nonNegative();
  if (const auto torque = r.optional("rollingTorque"))
    p.rollingTorque = torque->oneOf({"opposing", "eq3711"}) == 0 ? RollingTorque::Opposing : RollingTorque::Eq3711;
  r.finish();
  return p;
}

}  // namespace fracviz
