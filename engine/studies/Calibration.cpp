#include "engine/studies/Calibration.hpp"

#include "engine/laws/fractional/FractionalLaw.hpp"
#include "engine/studies/HeadOnCollision.hpp"
#include "engine/laws/HertzLaw.hpp"
#include "engine/laws/KuwabaraKonoLaw.hpp"
#include "engine/laws/LinearLaw.hpp"
#include "engine/laws/WaltonBraunLaw.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <sstream>

namespace fracviz {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kStepsPerCollision = 200;  // the experiment's step: t_c / 200 (docs/numerics.md)

std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

void validate(const CalibrationTarget& t) {
  auto positive = [](double v, const char* what) {
    if (!(v > 0) || !std::isfinite(v)) throw CalibrationError(std::string(what) + ": must be > 0, got " + number(v));
  };
  positive(t.effectiveMass, "effective mass");
  positive(t.impactSpeed, "impact speed");
  positive(t.collisionalTime, "collisional time");
  if (!(t.restitution > 0 && t.restitution < 1))
    throw CalibrationError("restitution: must be in (0, 1) for a dissipative law, got " + number(t.restitution));
}

CollisionRecord simulate(const CalibrationTarget& t, std::shared_ptr<const NormalLaw> law) {
  HeadOn setup;
  setup.effectiveMass = t.effectiveMass;
  setup.impactSpeed = t.impactSpeed;
  setup.withWall = t.withWall;
  setup.timeStep = t.collisionalTime / kStepsPerCollision;
  setup.gap = 0.123 * setup.timeStep * t.impactSpeed;  // begin inside the first step
  const CollisionRecord r = collideHeadOn(setup, std::move(law), 100 * t.collisionalTime);
  if (r.end == EndCriterion::Unfinished)
    throw CalibrationError("the collision did not end within 100 t_c: no coefficient of this law reaches the target");
  return r;
}

// The x in [low, high] where restitution(x) = target (GSL Brent); restitution monotone on it.
double solve(const std::function<double(double)>& restitution, double target, double low, double high,
             const std::string& law, const std::string& parameter) {
  const std::function<double(double)> f = [&](double x) { return restitution(x) - target; };
  const double fLow = f(low), fHigh = f(high);
  if (fLow * fHigh > 0)
    throw CalibrationError("restitution: " + law + " cannot reach e = " + number(target) + "; over " + parameter +
                           " in [" + number(low) + ", " + number(high) + "] it spans [" +
                           number(std::min(fLow, fHigh) + target) + ", " + number(std::max(fLow, fHigh) + target) + "]");
  gsl_function fn{[](double x, void* p) { return (*static_cast<const std::function<double(double)>*>(p))(x); },
                  const_cast<std::function<double(double)>*>(&f)};
  std::unique_ptr<gsl_root_fsolver, decltype(&gsl_root_fsolver_free)> solver(
      gsl_root_fsolver_alloc(gsl_root_fsolver_brent), &gsl_root_fsolver_free);
  gsl_error_handler_t* previous = gsl_set_error_handler_off();
  gsl_root_fsolver_set(solver.get(), &fn, low, high);
  double root = 0.5 * (low + high);
  for (int iter = 0; iter < 200; ++iter) {
    if (gsl_root_fsolver_iterate(solver.get()) != GSL_SUCCESS) break;
    root = gsl_root_fsolver_root(solver.get());
    const double a = gsl_root_fsolver_x_lower(solver.get()), b = gsl_root_fsolver_x_upper(solver.get());
    if (gsl_root_test_interval(a, b, 0.0, 1e-12) == GSL_SUCCESS) break;
  }
  gsl_set_error_handler(previous);
  return root;
}

CalibratedLaw finish(const CalibrationTarget& t, std::string name, std::shared_ptr<const NormalLaw> law,
                     std::vector<Coefficient> coefficients) {
  CalibratedLaw out{std::move(name), law, std::move(coefficients), {}};
  out.check = simulate(t, law);
  return out;
}
}  // namespace

double CalibratedLaw::coefficient(const std::string& wanted) const {
  for (const Coefficient& c : coefficients)
    if (c.name == wanted) return c.value;
  throw std::out_of_range("calibrated " + name + " has no coefficient " + wanted);
}

CalibratedLaw calibrateLinearOverlapEnd(const CalibrationTarget& t) {
  validate(t);
  const double omega = kPi / t.collisionalTime, gamma = -std::log(t.restitution) / t.collisionalTime;
  const double k = t.effectiveMass * (omega * omega + gamma * gamma), c = 2 * t.effectiveMass * gamma;
  return finish(t, "linear1", std::make_shared<LinearLaw>(k, c, true), {{"k", k, "kg/s^2"}, {"c", c, "kg/s"}});
}

CalibratedLaw calibrateLinearForceEnd(const CalibrationTarget& t) {
  validate(t);
  const double m = t.effectiveMass;
  const double k0 = m * std::pow(kPi / t.collisionalTime, 2);  // undamped estimate
  auto law = [](double k, double c) { return std::make_shared<LinearLaw>(k, c, false); };
  // e depends on the damping ratio c / (2 sqrt(m k)) only: solve for c at k0 ...
  const double critical = 2 * std::sqrt(m * k0);
  const double c0 = solve([&](double c) { return simulate(t, law(k0, c)).restitution(); }, t.restitution,
                          1e-6 * critical, 5 * critical, "linear2", "the damping c");
  // ... then t_c ~ sqrt(m/k) at a fixed damping ratio: scale k by lambda, c by sqrt(lambda).
  const double lambda = std::pow(simulate(t, law(k0, c0)).collisionalTime() / t.collisionalTime, 2);
  const double k = lambda * k0, c = std::sqrt(lambda) * c0;
  return finish(t, "linear2", law(k, c), {{"k", k, "kg/s^2"}, {"c", c, "kg/s"}});
}

CalibratedLaw calibrateKuwabaraKono(const CalibrationTarget& t) {
  validate(t);
  const double m = t.effectiveMass, v0 = t.impactSpeed;
  // Undamped Hertz: t_c = 3.2145 (m/k)^(2/5) v0^(-1/5).
  const double k0 = m * std::pow(3.2145 / t.collisionalTime, 2.5) / std::sqrt(v0);
  auto law = [](double k, double c) { return std::make_shared<KuwabaraKonoLaw>(k, c); };
  // Time scale T ~ (m / (k sqrt v0))^(2/5); e depends on c v0^(1/2) T^(3/2) / m ~ c k^(-3/5) only.
  const double cScale = m / (std::sqrt(v0) * std::pow(t.collisionalTime, 1.5));
  const double c0 = solve([&](double c) { return simulate(t, law(k0, c)).restitution(); }, t.restitution,
                          1e-6 * cScale, 20 * cScale, "non-linear", "the damping c");
  const double lambda = std::pow(simulate(t, law(k0, c0)).collisionalTime() / t.collisionalTime, 2.5);
  const double k = lambda * k0, c = std::pow(lambda, 0.6) * c0;
  return finish(t, "non-linear", law(k, c), {{"k", k, "kg/(s^2 m^0.5)"}, {"c", c, "kg/(s m^0.5)"}});
}

CalibratedLaw calibrateHertz(const CalibrationTarget& t) {
  validate(t);
  const double m = t.effectiveMass;
  // Undamped Hertz, as Kuwabara-Kono's: t_c = 3.2145 (m/k)^(2/5) v0^(-1/5), an estimate to start from.
  const double k0 = m * std::pow(3.2145 / t.collisionalTime, 2.5) / std::sqrt(t.impactSpeed);
  auto law = [](double k, double c) { return std::make_shared<HertzLaw>(k, c); };
  // e depends on c / sqrt(m k) alone (Tsuji's damping): solve for c at k0, then t_c ~ k^(-2/5) at a
  // fixed c / sqrt(m k): scale k by lambda, c by sqrt(lambda).
  const double cScale = std::sqrt(m * k0);
  const double c0 = solve([&](double c) { return simulate(t, law(k0, c)).restitution(); }, t.restitution,
                          1e-6 * cScale, 20 * cScale, "hertz", "the damping c");
  const double lambda = std::pow(simulate(t, law(k0, c0)).collisionalTime() / t.collisionalTime, 2.5);
  const double k = lambda * k0, c = std::sqrt(lambda) * c0;
  return finish(t, "hertz", law(k, c), {{"k", k, "kg/(s^2 m^0.5)"}, {"c", c, "kg/(s m^0.25)"}});
}

CalibratedLaw calibrateWaltonBraun(const CalibrationTarget& t) {
  validate(t);
  const double e = t.restitution;
  const double k1 = t.effectiveMass * std::pow(kPi * (1 + e) / (2 * t.collisionalTime), 2);
  const double k2 = k1 / (e * e);
  return finish(t, "hysteretic", std::make_shared<WaltonBraunLaw>(k1, k2), {{"k1", k1, "kg/s^2"}, {"k2", k2, "kg/s^2"}});
}

namespace {
// The fractional law with K = c^a k^(1-a) set to give the time scale T: m / K = T^(2-a).
// The damping c that gives the fractional law the time scale T: m / K = T^(2-a), K = c^a k^(1-a) (eq31).
double dampingForScale(double m, double k, double a, double timeScale) {
  const double K = m / std::pow(timeScale, 2 - a);
  return std::pow(K / std::pow(k, 1 - a), 1 / a);
}

std::shared_ptr<const NormalLaw> fractionalWithScale(double m, double k, double a, double timeScale) {
  return std::make_shared<FractionalLaw>(k, dampingForScale(m, k, a, timeScale), a);
}

CalibratedLaw fractionalFor(const CalibrationTarget& t, double k, double a) {
  // t_c is proportional to T = (m/K)^(1/(2-a)): one simulation gives the ratio.
  const double T0 = t.collisionalTime / kPi;
  const double tc0 = simulate(t, fractionalWithScale(t.effectiveMass, k, a, T0)).collisionalTime();
  const double c = dampingForScale(t.effectiveMass, k, a, T0 * t.collisionalTime / tc0);
  return finish(t, "fractional", std::make_shared<FractionalLaw>(k, c, a), {{"k", k, "kg/s^2"}, {"c", c, "kg/s"}, {"a", a, "1"}});
}
}  // namespace

CalibratedLaw calibrateFractional(const CalibrationTarget& t, double k) {
  validate(t);
  if (!(k > 0)) throw CalibrationError("fractional stiffness k: must be > 0, got " + number(k));
  const double T0 = t.collisionalTime / kPi;
  const double a = solve([&](double trial) { return simulate(t, fractionalWithScale(t.effectiveMass, k, trial, T0)).restitution(); },
                         t.restitution, 1e-3, 0.95, "fractional", "the conversion degree a");
  return fractionalFor(t, k, a);
}

CalibratedLaw calibrateFractionalDamping(const CalibrationTarget& t, double k, double a) {
  validate(t);
  if (!(k > 0)) throw CalibrationError("fractional stiffness k: must be > 0, got " + number(k));
  if (!(a > 0 && a < 1)) throw CalibrationError("conversion degree a: must be in (0, 1), got " + number(a));
  return fractionalFor(t, k, a);
}

CalibratedLaw calibrateLaw(std::string_view type, const CalibrationTarget& t) {
  if (type == "linear") return calibrateLinearForceEnd(t);
  if (type == "kuwabara-kono") return calibrateKuwabaraKono(t);
  if (type == "walton-braun") return calibrateWaltonBraun(t);
  if (type == "hertz") return calibrateHertz(t);
  if (type == "fractional") return calibrateFractional(t, calibrateLinearForceEnd(t).coefficient("k"));
  throw CalibrationError("the law " + std::string(type) + " has no calibration from t_c and e");
}

bool hasCalibration(std::string_view type) {
  for (std::string_view known : {"linear", "kuwabara-kono", "walton-braun", "hertz", "fractional"})
    if (type == known) return true;
  return false;
}

std::vector<CalibratedLaw> calibrateAll(const CalibrationTarget& t, double fractionalStiffness) {
  std::vector<CalibratedLaw> laws;
  laws.push_back(calibrateLinearOverlapEnd(t));
  laws.push_back(calibrateLinearForceEnd(t));
  laws.push_back(calibrateKuwabaraKono(t));
  laws.push_back(calibrateWaltonBraun(t));
  const double k = fractionalStiffness > 0 ? fractionalStiffness : laws[1].coefficient("k");
  laws.push_back(calibrateFractional(t, k));
  return laws;
}

}  // namespace fracviz
