// The crossing locator of the event engine (engine/events/EventLocator.hpp): GSL's Brent on a step.
#include "engine/events/EventLocator.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace fracviz;

TEST_CASE("locateCrossing: the crossing inside the step to the tolerance, at 0, or none") {
  const double h = 1e-6, tolerance = 1e-15;
  const double tau = locateCrossing([](double x) { return x - 3.7e-7; }, h, tolerance);
  CHECK(tau >= 3.7e-7);
  CHECK(tau - 3.7e-7 <= tolerance);
  CHECK(locateCrossing([](double x) { return x; }, h, tolerance) == 0.0);        // g(0) >= 0
  CHECK(locateCrossing([](double x) { return x - 2e-6; }, h, tolerance) < 0.0);  // g(h) < 0
}

TEST_CASE("locateCrossing: an end that is not finite locates nothing, the same way every time") {
  // A trial state that overflowed: Brent cannot start from such an end. Before, the solver went on
  // from a state it had not set, and a run that blew up took a different path from run to run.
  const double h = 1e-6, tolerance = 1e-15;
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  CHECK(locateCrossing([&](double x) { return x < h ? x - 3.7e-7 : nan; }, h, tolerance) < 0.0);
  CHECK(locateCrossing([&](double x) { return x < h ? x - 3.7e-7 : inf; }, h, tolerance) < 0.0);
  CHECK(locateCrossing([&](double x) { return x > 0 ? x - 3.7e-7 : nan; }, h, tolerance) < 0.0);
}
