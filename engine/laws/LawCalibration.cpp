#include "engine/laws/LawCalibration.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace fracviz {

std::string calibrationNumber(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

double LawFit::coefficient(const std::string& wanted) const {
  for (const Coefficient& c : coefficients)
    if (c.name == wanted) return c.value;
  throw std::out_of_range("calibrated " + name + " has no coefficient " + wanted);
}

void validateTarget(const CalibrationTarget& t) {
  auto positive = [](double v, const char* what) {
    if (!(v > 0) || !std::isfinite(v))
      throw CalibrationError(std::string(what) + ": must be > 0, got " + calibrationNumber(v));
  };
  positive(t.effectiveMass, "effective mass");
  positive(t.impactSpeed, "impact speed");
  positive(t.collisionalTime, "collisional time");
  if (!(t.restitution > 0 && t.restitution < 1))
    throw CalibrationError("restitution: must be in (0, 1) for a dissipative law, got " +
                           calibrationNumber(t.restitution));
}

double solveRestitution(const std::function<double(double)>& restitution, double target, double low, double high,
                        const std::string& law, const std::string& parameter) {
  const std::function<double(double)> f = [&](double x) { return restitution(x) - target; };
  const double fLow = f(low), fHigh = f(high);
  if (fLow * fHigh > 0)
    throw CalibrationError("restitution: " + law + " cannot reach e = " + calibrationNumber(target) + "; over " +
                           parameter + " in [" + calibrationNumber(low) + ", " + calibrationNumber(high) +
                           "] it spans [" + calibrationNumber(std::min(fLow, fHigh) + target) + ", " +
                           calibrationNumber(std::max(fLow, fHigh) + target) + "]");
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

StiffnessAndDamping fitDampingThenStiffness(const CalibrationTarget& t, const HeadOnTrial& trial,
                                            const std::function<std::shared_ptr<const NormalLaw>(double, double)>& law,
                                            double k0, double low, double high, double timePower,
                                            const std::function<double(double)>& dampingScale, const std::string& name) {
  const double c0 =
      solveRestitution([&](double c) { return trial(law(k0, c)).restitution; }, t.restitution, low, high, name,
                       "the damping c");
  const double lambda = std::pow(trial(law(k0, c0)).collisionalTime / t.collisionalTime, timePower);
  return StiffnessAndDamping{lambda * k0, dampingScale(lambda) * c0};
}

}  // namespace fracviz
