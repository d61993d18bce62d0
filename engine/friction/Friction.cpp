#include "engine/friction/Friction.hpp"

#include "engine/friction/TorsionSlidingFunctions.hpp"

#include <cmath>
#include <limits>

namespace fracviz {

std::string_view toString(FrictionState s) {
  switch (s) {
    case FrictionState::None: return "none";
    case FrictionState::Static: return "static";
    case FrictionState::Rolling: return "rolling";
    case FrictionState::Sliding: return "torsion-sliding";
  }
  return "?";
}

double FrictionParameters::coefficient(double slipSpeed) const {
  return dynamicCoefficient + (staticCoefficient - dynamicCoefficient) * std::exp(-velocityDecay * slipSpeed);
}

TangentialKinematics tangentialKinematics(const ContactGeometry& g, const RelativeVelocity& u, const Vec3& wi,
                                          const Vec3& wj) {
  TangentialKinematics k;
  const Vec3& n = g.normal;
  k.slip = u.total - u.total.dot(n) * n;
  const Vec3 w = wi - wj;
  k.spin = w.dot(n);
  k.rolling = w - k.spin * n;
  const double torsionSpeed = 0.5 * g.width * std::abs(k.spin);
  k.lambda = torsionSpeed > 0 ? k.slip.norm() / torsionSpeed : std::numeric_limits<double>::infinity();
  return k;
}

Vec3 torsionTorque(const FrictionParameters& p, const ContactGeometry& g, const TangentialKinematics& k,
                   double normalForce, double mu) {
  // eq42: M = -1/2 T(lambda) |eta| mu N sgn(w_i,zeta - w_j,zeta); the sign smoothed by eq47 on the
  // torsion speed (w/2) |spin|, the velocity scale eq47's eps are given in.
  const double sign = smoothedSign(0.5 * g.width * k.spin, p.eps1, p.eps2);
  return -0.5 * torsionFraction(k.lambda) * g.width * mu * normalForce * sign * g.normal;
}

TangentialLoad torsionSliding(const FrictionParameters& p, const ContactGeometry& g, const ContactFrame& frame,
                              const TangentialKinematics& k, double normalForce) {
  TangentialLoad load;
  const double speed = k.slip.norm();
  const double mu = p.coefficient(speed);
  const double magnitude = mu * slidingFraction(k.lambda) * normalForce;
  if (p.direction == FrictionDirection::Vector) {
    if (speed > 0) load.force = -magnitude * smoothedSign(speed, p.eps1, p.eps2) * k.slip / speed;  // eq36
  } else {  // eq36 as written: each local tangent component on its own
    const double ux = k.slip.dot(frame.xi), uy = k.slip.dot(frame.eta);
    load.force = -magnitude * (smoothedSign(ux, p.eps1, p.eps2) * frame.xi + smoothedSign(uy, p.eps1, p.eps2) * frame.eta);
  }
  const Vec3 torsion = torsionTorque(p, g, k, normalForce, mu);
  load.torqueI = g.branchI.cross(load.force) + torsion;  // eq41 (physical branch vector) + eq42
  load.torqueJ = g.branchJ.cross(-load.force) - torsion;
  return load;
}

Vec3 rollingResistance(const FrictionParameters& p, const ContactGeometry& g, const TangentialKinematics& k,
                       double normalForce, double effectiveRadius) {
  const double rate = k.rolling.norm();
  if (rate == 0) return Vec3::Zero();
  const double sign = smoothedSign(rate * effectiveRadius, p.eps1, p.eps2);
  return -p.rollingLever * g.width * normalForce * sign * k.rolling / rate;
}

}  // namespace fracviz
