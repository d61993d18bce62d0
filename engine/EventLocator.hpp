#pragma once
// Locates where a function of the step length crosses zero inside a step (GSL Brent).
#include <functional>

namespace fracviz {

// g(0) < 0 <= g(h) expected. Returns tau in [0, h] with g(tau) >= 0, the crossing bracketed to
// |bracket| <= tolerance (absolute, in the units of tau). If g(0) >= 0 the crossing is at 0.
double locateCrossing(const std::function<double(double)>& g, double h, double tolerance);

}  // namespace fracviz
