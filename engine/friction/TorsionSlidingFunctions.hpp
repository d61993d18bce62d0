#pragma once
// Farkas et al. (PRL 90, 248302): the coupling of sliding and torsion on a circular contact with a
// uniform pressure (eq362, eq43), as functions of lambda = |u_t| / (w/2 |w_n|) (eq363).
//   F(lambda): the sliding force as a fraction of mu N.  F(0) = 0, F(inf) = 1.
//   T(lambda): the torsion torque as a fraction of (w/2) mu N.  T(0) = 2/3, T(inf) = 0.
// The complete elliptic integrals by the arithmetic-geometric mean (engine/friction/CompleteEllipticIntegrals.hpp).
namespace fracviz {

double slidingFraction(double lambda);  // F, eq362
double torsionFraction(double lambda);  // T, eq43

// eq47: the sign with a dead zone |x| <= eps1 and a linear ramp up to eps2 (0 <= eps1 < eps2).
double smoothedSign(double x, double eps1, double eps2);

}  // namespace fracviz
