#pragma once
// Tangential contact mechanics (docs/physics.md, "Friction"): the friction state of a contact
// (eq28, eq38), coupled torsion-sliding (eq36, eq361-eq363, eq41-eq43, after Farkas et al.), and the
// rolling-resistance torque (eq44). The rolling state's tangential force is a constraint that needs
// the other forces on both bodies; World computes it (eq37, eq371).
#include "engine/core/ContactFrame.hpp"
#include "engine/core/ContactGeometry.hpp"

#include <string_view>

namespace fracviz {

// The numbering is the one written to the contact outputs (docs/output-format.md).
enum class FrictionState { None = 0, Static = 1, Rolling = 2, Sliding = 3 };  // Sliding: torsion-sliding
std::string_view toString(FrictionState s);

enum class FrictionDirection {
  Vector,        // T = -mu F N sgn~(|u_t|) u_t/|u_t|: |T| <= mu N in any frame (default)
  PerComponent,  // eq36 as written: sgn~ of each tangent component; up to sqrt(2) mu N, frame-dependent
};

// Which way eq44's rolling-resistance torque ss x N acts.
enum class RollingTorque {
  Opposing,  // against the relative rolling, the offset along the rolling direction (default)
  Eq3711,    // eq3711 as printed: the xi offset from sgn u_eta^rot, the eta offset from sgn u_xi^rot, so
             // the torque about xi follows the rolling about eta: perpendicular to the rotation
};

struct FrictionParameters {
  double staticCoefficient = 0;   // mu_s; 0: frictionless
  double dynamicCoefficient = 0;  // mu_d
  double velocityDecay = 0;       // eq361's a [s/m]: mu = mu_d + (mu_s - mu_d) exp(-a |u_t|)
  double eps1 = 1e-6;             // eq47 dead zone [m/s]
  double eps2 = 1e-4;             // eq47 end of the ramp [m/s]
  FrictionDirection direction = FrictionDirection::Vector;
  double rollingLever = 0.5;      // eq44: the pressure offset as a fraction of the width, at most 1/2 on the patch
  RollingTorque rollingTorque = RollingTorque::Opposing;
  bool enabled() const { return staticCoefficient > 0; }
  double coefficient(double slipSpeed) const;  // eq361
};

// The relative motion at the contact point in the contact's terms.
struct TangentialKinematics {
  Vec3 slip = Vec3::Zero();     // tangential part of the contact-point relative velocity (eq28's u_lin - u_rot)
  double slipSpeed = 0;         // |slip|
  double spin = 0;              // (w_i - w_j) . n: relative rotation about the normal (torsion)
  Vec3 rolling = Vec3::Zero();  // tangential part of w_i - w_j: relative rolling
  Vec3 rotational = Vec3::Zero();  // tangential part of u_rot, the contact point's velocity from the rotations
  double lambda = 0;            // eq363: |slip| / (w/2 |spin|) (infinite without spin or width)
};
TangentialKinematics tangentialKinematics(const ContactGeometry& g, const RelativeVelocity& u, const Vec3& wi,
                                          const Vec3& wj);

// Loads on body i (j takes the opposite force; torques are given for both).
struct TangentialLoad {
  Vec3 force = Vec3::Zero();    // on i, tangential
  Vec3 torqueI = Vec3::Zero();  // s_i x force + torsion + rolling resistance
  Vec3 torqueJ = Vec3::Zero();  // s_j x (-force) - torsion - rolling resistance
};

// Torsion-sliding (eq36 force, eq41 torque, eq42 torsion torque) for the normal force N >= 0.
TangentialLoad torsionSliding(const FrictionParameters& p, const ContactGeometry& g, const ContactFrame& frame,
                              const TangentialKinematics& k, double normalForce);

// The relative rotation of a contact that does not slide, and what one step can stop of it. The
// resisting torques of such a contact (torsion, rolling resistance) are at most what brings the
// relative rotation to rest within one step, so that they never reverse it: this stands in for
// eq47's ramp, whose velocity scale would give these torques time constants far below any step.
struct RotationalStop {
  double inertia = 0;   // of the relative rotation: 1 / (1/J_i + 1/J_j), or J_i against a wall
  double timeStep = 0;
  double torqueToStop(double rate) const { return inertia * rate / timeStep; }
};
RotationalStop rotationalStop(double inertiaI, double inertiaJ, double timeStep);  // inertiaJ 0: a wall

// The torsion torque (eq42) on i of a contact that does not slide (eq40, lambda = 0, so T = 2/3):
// w/3 mu_s N against the spin, at most the torque that stops the spin within one step.
Vec3 heldTorsionTorque(const FrictionParameters& p, const ContactGeometry& g, const TangentialKinematics& k,
                       double normalForce, const RotationalStop& stop);

// Rolling resistance (eq44's ss x N) on i: opposite to the relative rolling, lever * width * N, at
// most the torque that stops the rolling within one step. With RollingTorque::Eq3711, eq3711 as
// printed instead, in the contact's frame: lever * width * N on each tangent axis, signed by eq47 on
// the other axis's component of u_rot, and no stop (it does not oppose the rotation).
Vec3 rollingResistance(const FrictionParameters& p, const ContactGeometry& g, const ContactFrame& frame,
                       const TangentialKinematics& k, double normalForce, const RotationalStop& stop);

// Whether the two torques above hold the relative rotation at rest (each below its maximum, or the
// rotation inside eq47's dead zone): the contact is then static rather than rolling.
// relativeOmega: w_i - w_j.
bool rotationHeld(const FrictionParameters& p, const ContactGeometry& g, const Vec3& relativeOmega, double normalForce,
                  const RotationalStop& stop);

}  // namespace fracviz
