#pragma once
// What a law needs to calibrate itself from a target collisional time and restitution (the paper's
// Table 1): the target, a trial of the head-on collision with a candidate law (the experiment lives
// in engine/studies/, which runs it on the event engine), and the root finding they share. Each
// law's own fit sits in its file, and its registry row names it (engine/laws/LawRegistry.hpp).
#include "engine/laws/NormalLaw.hpp"

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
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

// A law fitted to a target: its name in the tables (linear1, linear2, non-linear, hysteretic,
// fractional, hertz), the law and its coefficients.
struct LawFit {
  std::string name;
  std::shared_ptr<const NormalLaw> law;
  std::vector<Coefficient> coefficients;
  double coefficient(const std::string& name) const;  // the value of the named coefficient
};

// The target's head-on collision simulated with a candidate law: its t_c and e. Throws
// CalibrationError if the collision does not end.
struct TrialCollision {
  double collisionalTime = 0;
  double restitution = 0;
};
using HeadOnTrial = std::function<TrialCollision(std::shared_ptr<const NormalLaw>)>;

// Throws CalibrationError unless the target is physical: m_eff, v0, t_c > 0 and e in (0, 1).
void validateTarget(const CalibrationTarget& target);

// The x in [low, high] where restitution(x) = target (GSL Brent), restitution monotone on it; else
// CalibrationError naming the law and the parameter with the range of e it spans.
double solveRestitution(const std::function<double(double)>& restitution, double target, double low, double high,
                        const std::string& law, const std::string& parameter);

// The fit of a law with a stiffness k and a damping c whose restitution depends on one combination
// of the two (a damping ratio): c solved in [low, high] for the target's e at a first stiffness k0,
// then k scaled by lambda = (t_c(k0, c0) / t_c)^timePower and c by dampingScale(lambda), which keeps
// that combination and brings t_c to the target. law(k, c) builds the candidate; `name` is the
// law's in messages.
struct StiffnessAndDamping {
  double stiffness = 0, damping = 0;
};
StiffnessAndDamping fitDampingThenStiffness(const CalibrationTarget& target, const HeadOnTrial& trial,
                                            const std::function<std::shared_ptr<const NormalLaw>(double, double)>& law,
                                            double k0, double low, double high, double timePower,
                                            const std::function<double(double)>& dampingScale, const std::string& name);

// A number in calibration messages.
std::string calibrationNumber(double x);

}  // namespace fracviz
