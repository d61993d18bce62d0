// The complete elliptic integrals by the arithmetic-geometric mean (engine/friction/CompleteEllipticIntegrals.hpp).
#include "engine/friction/CompleteEllipticIntegrals.hpp"

#include <catch2/catch.hpp>
#include <gsl/gsl_mode.h>
#include <gsl/gsl_sf_ellint.h>

#include <cmath>
#include <numbers>

using namespace fracviz;

namespace {
double relative(double value, double reference) { return std::abs(value / reference - 1); }
}  // namespace

TEST_CASE("K and E against 40-digit values, from k = 2^-10 to 1 - 2^-40") {
  // mpmath 1.3 at 40 digits, ellipk(k^2) and ellipe(k^2) (mpmath takes the parameter m = k^2); every
  // k here is a double exactly, so the values are those of the very argument passed.
  struct Reference {
    double k, K, E;
  };
  const Reference references[] = {
      {0.0009765625, 1.570796701302125813, 1.5707959522878013597},
      {0.125, 1.5769867712158131421, 1.5646423092625568944},
      {0.5, 1.6857503548125960429, 1.4674622093394271555},
      {0.75, 1.9109897807518291966, 1.3184721079946209974},
      {0.9375, 2.488400491401035161, 1.1215931702323738421},
      {0.99609375, 3.8187937274715881846, 1.0129485149211690803},
      {0.99999904632568359375, 7.9711961389836741945, 1.0000071250860012987},
      {0.9999999999990905052982270717620849609375, 14.902664382045373726, 1.0000000000130991469},
  };
  for (const Reference& r : references) {
    INFO("k = " << r.k);
    const CompleteEllipticIntegrals v = completeEllipticIntegrals(r.k);
    CHECK(relative(v.K, r.K) < 1e-15);
    CHECK(relative(v.E, r.E) < 1e-14);
    const CompleteEllipticIntegrals mirrored = completeEllipticIntegrals(-r.k);  // even in k
    CHECK(mirrored.K == v.K);
    CHECK(mirrored.E == v.E);
  }
}

TEST_CASE("K and E: the ends of the modulus, and NaN outside it") {
  const CompleteEllipticIntegrals atZero = completeEllipticIntegrals(0.0);
  CHECK(atZero.K == Approx(std::numbers::pi / 2).epsilon(1e-16));
  CHECK(atZero.E == Approx(std::numbers::pi / 2).epsilon(1e-16));
  const CompleteEllipticIntegrals atOne = completeEllipticIntegrals(1.0);
  CHECK(std::isinf(atOne.K));
  CHECK(atOne.E == 1.0);
  for (double outside : {1.0 + 1e-15, -2.0, std::nan("")}) {
    const CompleteEllipticIntegrals v = completeEllipticIntegrals(outside);
    CHECK(std::isnan(v.K));
    CHECK(std::isnan(v.E));
  }
}

TEST_CASE("K and E: Legendre's relation, and GSL's values where GSL keeps double precision") {
  // DLMF 19.7.1: E(k) K(k') + E(k') K(k) - K(k) K(k') = pi / 2, k' = sqrt(1 - k^2).
  for (double k = 0.01; k < 1; k += 0.01) {
    INFO("k = " << k);
    const double complement = std::sqrt((1 - k) * (1 + k));
    const CompleteEllipticIntegrals v = completeEllipticIntegrals(k), w = completeEllipticIntegrals(complement);
    CHECK(relative(v.E * w.K + w.E * v.K - v.K * w.K, std::numbers::pi / 2) < 1e-14);
    // GSL (Carlson's R_F and R_D), an independent method; above k = 0.999 its K drifts (by 1.8e-10 at k = 1 - 7.4e-9).
    CHECK(relative(v.K, gsl_sf_ellint_Kcomp(k, GSL_PREC_DOUBLE)) < 1e-14);
    CHECK(relative(v.E, gsl_sf_ellint_Ecomp(k, GSL_PREC_DOUBLE)) < 1e-14);
  }
}
