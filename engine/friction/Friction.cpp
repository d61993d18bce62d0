#include "engine/friction/Friction.hpp"

#include "engine/friction/TorsionSlidingFunctions.hpp"

#include <algorithm>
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
  // A zero exponent (no decay, or no slip: eq40's bounds ask at 0) is exp(0) = 1, skipped for the
  // same bits; a NaN still gives NaN.
  const double exponent = -velocityDecay * slipSpeed;
  const double decay = exponent == 0 ? 1.0 : std::exp(exponent);
  return dynamicCoefficient + (staticCoefficient - dynamicCoefficient) * decay;
}

TangentialKinematics tangentialKinematics(const ContactGeometry& g, const RelativeVelocity& u, const Vec3& wi,
                                          const Vec3& wj) {
  TangentialKinematics k;
  const Vec3& n = g.normal;
  k.slip = u.total - u.total.dot(n) * n;
  k.slipSpeed = k.slip.norm();
  const Vec3 w = wi - wj;
  k.spin = w.dot(n);
  k.rolling = w - k.spin * n;
  k.rotational = u.rotational - u.rotational.dot(n) * n;
  const double torsionSpeed = 0.5 * g.width * std::abs(k.spin);
  k.lambda = torsionSpeed > 0 ? k.slipSpeed / torsionSpeed : std::numeric_limits<double>::infinity();
  return k;
}

namespace {
// eq42 while sliding: M = -1/2 T(lambda) |eta| mu N sgn(w_i,zeta - w_j,zeta). T falls as lambda^-3
// when the spin stops under a slip, so the sign needs no more than eq47's ramp on the torsion speed.
Vec3 slidingTorsionTorque(const FrictionParameters& p, const ContactGeometry& g, const TangentialKinematics& k,
                          double normalForce, double mu) {
  const double sign = smoothedSign(0.5 * g.width * k.spin, p.eps1, p.eps2);
  return -0.5 * torsionFraction(k.lambda) * g.width * mu * normalForce * sign * g.normal;
}

double maximumTorsion(const FrictionParameters& p, const ContactGeometry& g, double normalForce) {
  return g.width * p.coefficient(0.0) * normalForce / 3;  // eq42 at lambda = 0: 1/2 T(0) = 1/3
}

double maximumRollingResistance(const FrictionParameters& p, const ContactGeometry& g, double normalForce) {
  return p.rollingLever * g.width * normalForce;
}
}  // namespace

RotationalStop rotationalStop(double inertiaI, double inertiaJ, double timeStep) {
  return RotationalStop{inertiaJ > 0 ? inertiaI * inertiaJ / (inertiaI + inertiaJ) : inertiaI, timeStep};
}

Vec3 heldTorsionTorque(const FrictionParameters& p, const ContactGeometry& g, const TangentialKinematics& k,
                       double normalForce, const RotationalStop& stop) {
  const double rate = std::abs(k.spin);
  if (rate == 0) return Vec3::Zero();
  const double magnitude = std::min(maximumTorsion(p, g, normalForce), stop.torqueToStop(rate));
  return -std::copysign(magnitude, k.spin) * g.normal;
}

TangentialLoad torsionSliding(const FrictionParameters& p, const ContactGeometry& g, const ContactFrame& frame,
                              const TangentialKinematics& k, double normalForce) {
  TangentialLoad load;
  const double speed = k.slipSpeed;
  const double mu = p.coefficient(speed);
  const double magnitude = mu * slidingFraction(k.lambda) * normalForce;
  if (p.direction == FrictionDirection::Vector) {
    if (speed > 0) load.force = -magnitude * smoothedSign(speed, p.eps1, p.eps2) * k.slip / speed;  // eq36
  } else {  // eq36 as written: each local tangent component on its own
    const double ux = k.slip.dot(frame.xi), uy = k.slip.dot(frame.eta);
    load.force = -magnitude * (smoothedSign(ux, p.eps1, p.eps2) * frame.xi + smoothedSign(uy, p.eps1, p.eps2) * frame.eta);
  }
  const Vec3 torsion = slidingTorsionTorque(p, g, k, normalForce, mu);
  load.torqueI = g.branchI.cross(load.force) + torsion;  // eq41 (physical branch vector) + eq42
  load.torqueJ = g.branchJ.cross(-load.force) - torsion;
  return load;
}

Vec3 rollingResistance(const FrictionParameters& p, const ContactGeometry& g, const ContactFrame& frame,
                       const TangentialKinematics& k, double normalForce, const RotationalStop& stop) {
  if (p.rollingLever == 0) return Vec3::Zero();  // no resistance: what both forms below give, but a zero's sign
  if (p.rollingTorque == RollingTorque::Eq3711) {
    // ss' = |eta| [sgn u_eta^rot, sgn u_xi^rot, 0] and N' = [0, 0, -R] (the normal force on i points
    // from j to i), so ss' x N' = |eta| R [-sgn u_xi^rot, sgn u_eta^rot, 0].
    const double lever = p.rollingLever * g.width * normalForce;
    const double xi = smoothedSign(k.rotational.dot(frame.xi), p.eps1, p.eps2);
    const double eta = smoothedSign(k.rotational.dot(frame.eta), p.eps1, p.eps2);
    return lever * (-xi * frame.xi + eta * frame.eta);
  }
  const double rate = k.rolling.norm();
  if (rate == 0) return Vec3::Zero();
  const double magnitude = std::min(maximumRollingResistance(p, g, normalForce), stop.torqueToStop(rate));
  return -magnitude * k.rolling / rate;
}

bool rotationHeld(const FrictionParameters& p, const ContactGeometry& g, const Vec3& relativeOmega, double normalForce,
                  const RotationalStop& stop) {
  const double spin = relativeOmega.dot(g.normal);
  // At rest: the patch's edge moves by at most eq47's dead zone.
  auto held = [&](double rate, double maximum) {
    return 0.5 * g.width * rate <= p.eps1 || stop.torqueToStop(rate) <= maximum;
  };
  return held((relativeOmega - spin * g.normal).norm(), maximumRollingResistance(p, g, normalForce)) &&
         held(std::abs(spin), maximumTorsion(p, g, normalForce));
}

}  // namespace fracviz
