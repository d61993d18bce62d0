// The torsion-sliding coupling functions F and T (eq362, eq43) and the smoothed sign (eq47).
#include "engine/friction/TorsionSlidingFunctions.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace fracviz;

TEST_CASE("F and T: the limits of Farkas et al. and continuity at lambda = 1 to 1e-9") {
  CHECK(slidingFraction(0.0) == 0.0);
  CHECK(torsionFraction(0.0) == Approx(2.0 / 3.0).epsilon(1e-15));
  CHECK(slidingFraction(1e8) == Approx(1.0).epsilon(1e-15));
  CHECK(torsionFraction(1e8) < 1e-20);
  for (double delta : {1e-10, 1e-12}) {
    CHECK(std::abs(slidingFraction(1 - delta) - slidingFraction(1 + delta)) < 1e-9);
    CHECK(std::abs(torsionFraction(1 - delta) - torsionFraction(1 + delta)) < 1e-9);
  }
  CHECK(slidingFraction(1.0) == Approx(8 / (3 * std::numbers::pi)));
  CHECK(torsionFraction(1.0) == Approx(8 / (9 * std::numbers::pi)));
  // The series used where the closed forms cancel join them smoothly.
  for (double edge : {1e-3, 100.0}) {
    CHECK(std::abs(slidingFraction(edge * (1 - 1e-9)) - slidingFraction(edge * (1 + 1e-9))) < 1e-11);
    CHECK(std::abs(torsionFraction(edge * (1 - 1e-9)) - torsionFraction(edge * (1 + 1e-9))) < 1e-11);
  }
  // Monotone: sliding grows, torsion falls with lambda.
  double f = 0, t = 1;
  for (double lambda = 0.01; lambda < 1000; lambda *= 1.1) {
    CHECK(slidingFraction(lambda) > f);
    CHECK(torsionFraction(lambda) < t);
    f = slidingFraction(lambda);
    t = torsionFraction(lambda);
  }
}

TEST_CASE("eq47 smoothed sign: dead zone, linear ramp, saturation, odd") {
  CHECK(smoothedSign(0.5e-6, 1e-6, 1e-4) == 0.0);
  CHECK(smoothedSign(1e-6, 1e-6, 1e-4) == 0.0);
  CHECK(smoothedSign(5.05e-5, 1e-6, 1e-4) == Approx(0.5));
  CHECK(smoothedSign(-5.05e-5, 1e-6, 1e-4) == Approx(-0.5));
  CHECK(smoothedSign(1e-4, 1e-6, 1e-4) == 1.0);
  CHECK(smoothedSign(-3.0, 1e-6, 1e-4) == -1.0);
  // eq47 as printed: x / (eps2 - eps1) - eps1 / (eps2 - eps1) on the ramp.
  const double x = 3e-5;
  CHECK(smoothedSign(x, 1e-6, 1e-4) == Approx(x / (1e-4 - 1e-6) - 1e-6 / (1e-4 - 1e-6)));
}
