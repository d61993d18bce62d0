// Calibration from a target collisional time and restitution: the paper's Table 1.
#include "engine/studies/Calibration.hpp"
#include "engine/laws/LinearLaw.hpp"
#include "engine/studies/HeadOnCollision.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>

using namespace fracviz;

TEST_CASE("calibration reproduces Table 1 (m_eff 7.06858e-6 kg, 0.5 m/s, t_c = 1e-4 s, e = 0.5) within 1 %") {
  const CalibrationTarget target;  // the defaults are Table 1's experiment
  std::map<std::string, CalibratedLaw> got;
  for (CalibratedLaw& law : calibrateAll(target)) got[law.name] = law;
  REQUIRE(got.size() == 5);
  CHECK(got["linear1"].coefficient("k") == Approx(7316).epsilon(0.01));
  CHECK(got["linear1"].coefficient("c") == Approx(0.0979).epsilon(0.01));
  CHECK(got["linear2"].coefficient("k") == Approx(5225).epsilon(0.01));
  CHECK(got["linear2"].coefficient("c") == Approx(0.0981).epsilon(0.01));
  CHECK(got["non-linear"].coefficient("k") == Approx(1392000).epsilon(0.01));
  CHECK(got["non-linear"].coefficient("c") == Approx(33.885).epsilon(0.01));
  CHECK(got["hysteretic"].coefficient("k1") == Approx(3924).epsilon(0.01));
  CHECK(got["hysteretic"].coefficient("k2") == Approx(15697).epsilon(0.01));
  // Re-simulating each calibrated law on the engine's head-on collision hits the target.
  for (const auto& [name, law] : got) {
    INFO(name);
    CHECK(law.check.collisionalTime() == Approx(target.collisionalTime).epsilon(0.005));
    CHECK(law.check.restitution() == Approx(target.restitution).epsilon(0.005));
  }
  // Also at the step of the two-particle scene (t_c/50), not only at the calibration's t_c/200.
  for (const auto& [name, law] : got) {
    INFO(name << " at dt = 2e-6");
    const CollisionRecord r = collideHeadOn(HeadOn{}, law.law, 1e-2);
    CHECK(r.collisionalTime() == Approx(target.collisionalTime).epsilon(0.005));
    CHECK(r.restitution() == Approx(target.restitution).epsilon(0.005));
  }
}

TEST_CASE("fractional calibration with the paper's k = 5225 gives a = 0.3197 and c = 0.297 within 1 %") {
  const CalibratedLaw law = calibrateFractional(CalibrationTarget{}, 5225);
  CHECK(law.coefficient("a") == Approx(0.3197).epsilon(0.01));
  CHECK(law.coefficient("c") == Approx(0.297).epsilon(0.01));
  CHECK(law.check.restitution() == Approx(0.5).epsilon(0.005));
  // Any k has its own c (the paper's "many sets"): a is unchanged, c moves.
  const CalibratedLaw other = calibrateFractional(CalibrationTarget{}, 2 * 5225);
  CHECK(other.coefficient("a") == Approx(law.coefficient("a")).epsilon(1e-6));
  CHECK(other.coefficient("c") < 0.5 * law.coefficient("c"));
  CHECK(other.check.collisionalTime() == Approx(1e-4).epsilon(0.005));
}

TEST_CASE("particle-wall calibration (infinite mass): the column's t_c = 1e-4 s, e = 0.945 for one sphere") {
  CalibrationTarget wall{1.41e-5, 0.5, 1e-4, 0.945, true};
  for (const CalibratedLaw& law : calibrateAll(wall)) {
    INFO(law.name);
    CHECK(law.check.withWall);
    CHECK(law.check.collisionalTime() == Approx(1e-4).epsilon(0.005));
    CHECK(law.check.restitution() == Approx(0.945).epsilon(0.005));
  }
  // With a given a, only t_c is matched: a = 0.0258 has its own restitution (docs/numerics.md).
  const CalibratedLaw given = calibrateFractionalDamping(wall, 13600, 0.0258);
  CHECK(given.check.collisionalTime() == Approx(1e-4).epsilon(0.005));
  CHECK(given.check.restitution() == Approx(0.9515).epsilon(0.001));
}

TEST_CASE("unreachable or malformed targets are clear errors") {
  CHECK_THROWS_WITH(calibrateAll(CalibrationTarget{7e-6, 0.5, 1e-4, 1.2, false}),
                    Catch::Contains("restitution: must be in (0, 1)") && Catch::Contains("got 1.2"));
  CHECK_THROWS_WITH(calibrateAll(CalibrationTarget{7e-6, 0.5, 1e-4, 0.0, false}), Catch::Contains("restitution"));
  CHECK_THROWS_WITH(calibrateAll(CalibrationTarget{-1, 0.5, 1e-4, 0.5, false}),
                    Catch::Contains("effective mass: must be > 0, got -1"));
  CHECK_THROWS_WITH(calibrateLinearForceEnd(CalibrationTarget{7e-6, 0.5, 1e-4, 0.001, false}),
                    Catch::Contains("linear2 cannot reach e = 0.001"));
  CHECK_THROWS_AS(calibrateFractionalDamping(CalibrationTarget{}, 5225, 1.5), CalibrationError);
}

TEST_CASE("a head-on trial whose bodies never touch returns an unfinished record, and calibration says so",
          "[calibration]") {
  HeadOn setup;
  setup.gap = 1e-3;  // 2 ms at 0.5 m/s
  const CollisionRecord none = collideHeadOn(setup, std::make_shared<LinearLaw>(7316, 0.0979, false), 1e-4);
  CHECK(none.end == EndCriterion::Unfinished);
  CHECK(std::isnan(none.beginTime));
  // A collisional time the engine's steps cannot resolve: an error naming the cause, not a crash.
  CalibrationTarget t;
  t.collisionalTime = 1e-300;
  REQUIRE_THROWS_AS(calibrateLinearForceEnd(t), CalibrationError);
  REQUIRE_THROWS_WITH(calibrateLinearForceEnd(t), Catch::Contains("did not end within 100 t_c"));
}
