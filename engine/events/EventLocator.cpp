#include "engine/events/EventLocator.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <memory>
#include <stdexcept>

namespace fracviz {
namespace {
double trampoline(double x, void* params) { return (*static_cast<const std::function<double(double)>*>(params))(x); }
}  // namespace

double locateCrossing(const std::function<double(double)>& g, double h, double tolerance) {
  const double g0 = g(0.0);
  if (g0 >= 0) return 0.0;
  const double gh = g(h);
  if (gh < 0) return -1.0;  // no crossing

  gsl_function f{&trampoline, const_cast<std::function<double(double)>*>(&g)};
  std::unique_ptr<gsl_root_fsolver, decltype(&gsl_root_fsolver_free)> solver(
      gsl_root_fsolver_alloc(gsl_root_fsolver_brent), &gsl_root_fsolver_free);
  gsl_error_handler_t* previous = gsl_set_error_handler_off();
  // Brent needs finite values at both ends: gsl_root_fsolver_set refuses others and leaves the
  // solver's state unset, which the iterations would then read (found by valgrind: a run that
  // overflowed took a different path from run to run). Nothing is located then.
  if (gsl_root_fsolver_set(solver.get(), &f, 0.0, h) != GSL_SUCCESS) {
    gsl_set_error_handler(previous);
    return -1.0;
  }
  double lower = 0.0, upper = h;
  for (int iter = 0; iter < 200; ++iter) {
    if (gsl_root_fsolver_iterate(solver.get()) != GSL_SUCCESS) break;
    lower = gsl_root_fsolver_x_lower(solver.get());
    upper = gsl_root_fsolver_x_upper(solver.get());
    if (upper - lower <= tolerance) break;
  }
  gsl_set_error_handler(previous);
  // Brent keeps the root bracketed; return the end on the far side of the crossing.
  if (g(upper) >= 0) return upper;
  return g(lower) >= 0 ? lower : h;  // not reached for a continuous g
}

}  // namespace fracviz
