#pragma once
// Calibration of every normal law from a target collisional time and restitution (the paper's
// Table 1), solved on this engine's own head-on collision, so the coefficients reproduce the
// target here and not only in a separate model.
#include "engine/contact/CollisionRecord.hpp"
#include "engine/laws/NormalLaw.hpp"

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fracviz {

struct CalibrationTarget {
  double effectiveMass = 7.06858e-6;  // m_eff of the pair, or the sphere's mass against a wall
  double impactSpeed = 0.5;
  double collisionalTime = 1e-4;      // t_c = t_e - t_b
  double restitution = 0.5;           // e, in (0, 1)
  bool withWall = false;              // simulate a sphere against a wall instead of two spheres
};

// A target that no coefficient can reach, or a malformed one. The message names the quantity.
class CalibrationError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct Coefficient {
  std::string name;  // as in the scene format: k, c, k1, k2, a
  double value = 0;
  std::string unit;  // SI, e.g. "kg/s^2"
};

struct CalibratedLaw {
  std::string name;  // linear1, linear2, non-linear, hysteretic, fractional
  std::shared_ptr<const NormalLaw> law;
  std::vector<Coefficient> coefficients;
  double coefficient(const std::string& name) const;  // the value of the named coefficient
  CollisionRecord check;  // the calibrated law re-simulated on the target's head-on collision
};

// linear1: Cundall-Strack with tension, ends at zero overlap: the closed form
// k = m (omega_d^2 + gamma^2), c = 2 m gamma with omega_d = pi / t_c, gamma = -ln(e) / t_c.
CalibratedLaw calibrateLinearOverlapEnd(const CalibrationTarget& target);
// linear2: R = max(0, k zeta + c zeta'), ends at zero force: e depends on the damping ratio only;
// solved for it, then k, c scaled to t_c.
CalibratedLaw calibrateLinearForceEnd(const CalibrationTarget& target);
// Kuwabara-Kono: e depends on c~ k~^(-3/5) (at fixed m, v0) only; solved for it, then scaled to t_c.
CalibratedLaw calibrateKuwabaraKono(const CalibrationTarget& target);
// Hertz with Tsuji's damping: e depends on c / sqrt(m k) only; solved for it, then scaled to t_c.
CalibratedLaw calibrateHertz(const CalibrationTarget& target);
// Walton-Braun: e^2 = k1/k2 and t_c = pi/2 (sqrt(m/k1) + sqrt(m/k2)).
CalibratedLaw calibrateWaltonBraun(const CalibrationTarget& target);
// Fractional: e depends on a alone, solved for a; then c from t_c for the given stiffness k.
CalibratedLaw calibrateFractional(const CalibrationTarget& target, double stiffness);
// Fractional with a given conversion degree: c from t_c only; the restitution is then e(a)
// (reported in `check`, the target's restitution is not used).
CalibratedLaw calibrateFractionalDamping(const CalibrationTarget& target, double stiffness, double conversionDegree);

// The calibration of a law of the registry (engine/laws/LawRegistry.hpp) by its type: linear is
// linear2 (it ends at zero force, as the scenes run it), fractional takes linear2's k (as the paper).
// hasCalibration: the types calibrateLaw takes; CalibrationError for another.
CalibratedLaw calibrateLaw(std::string_view type, const CalibrationTarget& target);
bool hasCalibration(std::string_view type);

// The five laws of Table 1; the fractional law takes linear2's k unless `fractionalStiffness` > 0.
std::vector<CalibratedLaw> calibrateAll(const CalibrationTarget& target, double fractionalStiffness = 0);

}  // namespace fracviz
