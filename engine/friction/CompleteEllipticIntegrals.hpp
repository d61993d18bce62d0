#pragma once
// The complete elliptic integrals of the first and second kind of modulus k (DLMF 19.2.8),
//   K(k) = int_0^(pi/2) dtheta / sqrt(1 - k^2 sin^2 theta),   E(k) = int_0^(pi/2) sqrt(1 - k^2 sin^2 theta) dtheta,
// both at once by the arithmetic-geometric mean (DLMF 19.8.1, 19.8.6): a0 = 1, b0 = k' = sqrt(1 - k^2),
// c0 = k; a_{n+1} = (a_n + b_n)/2, b_{n+1} = sqrt(a_n b_n), c_{n+1} = (a_n - b_n)/2, then
//   K = pi / (2 M),   E = K (1 - sum_{n>=0} 2^(n-1) c_n^2),   M = lim a_n.
// The torsion-sliding law needs the pair at every step of every sliding contact (eq362, eq43).
//
// Written by hand, not taken from GSL: GSL's gsl_sf_ellint_Kcomp and _Ecomp (Carlson's R_F and
// R_D) took 440 ns for the pair on the benchmark machine, and were half of a friction step's time;
// this takes 45 ns (bench/elliptic_integrals.cpp; docs/performance.md, "Friction: the elliptic
// integrals and the held contacts"). The mean converges quadratically: 3 square roots reach double
// precision at k = 0.001, 5 at 0.5, 8 at
// 1 - 1e-13. Measured against 40-digit values (tests/test_complete_elliptic_integrals.cpp): K and E
// to 3e-16 and 4e-15 relative; GSL's K is off by up to 1.8e-10 for k within 1e-6 of 1 (at k = 1 - 7.4e-9).
namespace fracviz {

struct CompleteEllipticIntegrals {
  double K = 0, E = 0;
};

// 0 <= |k| < 1; k = +-1 gives K = infinity, E = 1; |k| > 1 or NaN gives NaN for both.
CompleteEllipticIntegrals completeEllipticIntegrals(double k);

}  // namespace fracviz
