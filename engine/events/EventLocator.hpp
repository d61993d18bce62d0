#pragma once
// Locates where a function of the step length crosses zero inside a step (GSL Brent).
#include <functional>

namespace fracviz {

// Returns tau in [0, h] with g(tau) >= 0, the crossing from g < 0 bracketed to
// |bracket| <= tolerance (absolute, in the units of tau). If g(0) >= 0 the crossing is at 0;
// if g(h) < 0 there is none and the result is negative. If g(0) or g(h) is not finite (a trial
// state that overflowed) nothing can be located: the result is negative too, and the caller's
// check of the state finds what went wrong.
double locateCrossing(const std::function<double(double)>& g, double h, double tolerance);

}  // namespace fracviz
