// The fractional interaction law in the two-particle problem: the claims of Fig. 2, the
// dimensional analysis of the restitution, and the convergence of the discrete operator.
#include "TwoBody.hpp"
#include "engine/laws/fractional/FractionalLaw.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>

using namespace fracviz;
using namespace fracviz::testing;

namespace {
CollisionRecord fig2(double a, double maxTime = 2e-3) {
  TwoBody p;  // m_eff = 7.06858e-6, v0 = 0.5, dt = 2e-6
  auto w = makeTwoBody(p, std::make_shared<FractionalLaw>(5000, 0.1, a));
  return firstCollision(*w, maxTime);
}
}  // namespace

TEST_CASE("a = 0: elastic, restitution 1 to 1e-6, overlap and force vanish together") {
  const CollisionRecord r = fig2(0.0);
  CHECK(r.restitution() == Approx(1.0).epsilon(1e-6));
  CHECK(r.end == EndCriterion::OverlapClosed);  // both criteria fire together; eq24 is reported
  CHECK(std::abs(r.residualOverlap) < 1e-9 * r.peakOverlap);
  CHECK(r.collisionalTime() == Approx(3.14159265358979 * std::sqrt(7.06858e-6 / 5000)).epsilon(1e-6));
}

TEST_CASE("Fig. 2 claims: t_c grows with a on [0,1], small a rebounds, a -> 1 stays deformed, a < 0 gains speed") {
  std::map<double, CollisionRecord> r;
  for (double a : {-0.2, -0.1, 0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0}) r[a] = fig2(a);
  const double inUnit[] = {0.0, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0};
  for (int k = 1; k < 7; ++k) {
    INFO("a = " << inUnit[k - 1] << " -> " << inUnit[k]);
    CHECK(r[inUnit[k]].collisionalTime() > r[inUnit[k - 1]].collisionalTime());
    CHECK(r[inUnit[k]].restitution() < r[inUnit[k - 1]].restitution());
  }
  for (double a : {0.1, 0.3}) {  // rebound dominates
    CHECK(r[a].outcome == Outcome::Rebound);
    CHECK(r[a].restitution() > 0.5);
  }
  for (double a : {0.9, 1.0}) {  // deformation dominates: the force vanishes with the overlap large
    CHECK(r[a].deformed);
    CHECK(r[a].residualOverlap > 0.5 * r[a].peakOverlap);
  }
  CHECK(std::abs(r[1.0].restitution()) < 1e-3);  // a = 1: R = c zeta', the pair sticks
  CHECK(r[1.0].end == EndCriterion::ForceDecayed);  // R decays exponentially: Def. 3
  for (double a : {-0.2, -0.1}) {  // the force lags the overlap: rebound faster than the impact
    CHECK(r[a].end == EndCriterion::OverlapClosed);
    CHECK(r[a].restitution() > 1.0);
  }
  CHECK(r[-0.2].restitution() > r[-0.1].restitution());
  CHECK(r[-0.2].collisionalTime() < r[-0.1].collisionalTime());  // larger |a| shortens t_c
}

TEST_CASE("Fig. 2 claims: a > 1 has not ended after 20 t_c(a=0) while its overlap keeps growing") {
  const double tcElastic = fig2(0.0).collisionalTime();
  for (double a : {1.1, 1.3}) {
    TwoBody p;
    auto w = makeTwoBody(p, std::make_shared<FractionalLaw>(5000, 0.1, a));
    w->advanceTo(10 * tcElastic);
    const double overlapHalfway = w->pairGeometry(0, 1).overlap;
    w->advanceTo(20 * tcElastic);
    INFO("a = " << a);
    CHECK(w->log().empty());
    REQUIRE(w->active().size() == 1);
    CHECK(w->pairGeometry(0, 1).overlap > overlapHalfway);
    CHECK(w->pairNormalVelocity(0, 1) > 0);  // still approaching
    CHECK(w->active()[0].force > 0);
    CHECK(w->active()[0].force < w->active()[0].record.peakForce);  // the force decays
  }
}

TEST_CASE("the restitution depends on a alone: k, c, m_eff and v0 change by large factors") {
  // m zeta'' = -K D^a zeta, K = c^a k^(1-a): time scale T = (m/K)^(1/(2-a)), overlap scale v0 T.
  for (double a : {-0.1, 0.3197, 0.7}) {
    struct Set { double k, c, m, v0; };
    const Set base{5225, 0.297, 7.06858e-6, 0.5}, scaled{522.5, 8.91, 3.53429e-4, 3.5};
    auto run = [&](const Set& s, double& timeScale) {
      const double K = std::pow(s.c, a) * std::pow(s.k, 1 - a);
      timeScale = std::pow(s.m / K, 1 / (2 - a));
      TwoBody p;
      p.effectiveMass = s.m;
      p.impactSpeed = s.v0;
      p.timeStep = timeScale / 200;
      p.gap = 0.123 * s.v0 * timeScale;
      auto w = makeTwoBody(p, std::make_shared<FractionalLaw>(s.k, s.c, a));
      return firstCollision(*w, 1e3 * timeScale);
    };
    double T0 = 0, T1 = 0;
    const CollisionRecord r0 = run(base, T0), r1 = run(scaled, T1);
    INFO("a = " << a << ": T ratio " << T1 / T0);
    REQUIRE(std::abs(std::log(T1 / T0)) > 1.0);  // the scaling is large
    CHECK(r1.restitution() == Approx(r0.restitution()).epsilon(1e-4));
    CHECK(r1.collisionalTime() / r0.collisionalTime() == Approx(T1 / T0).epsilon(1e-4));
    CHECK(r1.peakOverlap / r0.peakOverlap == Approx(T1 * 3.5 / (T0 * 0.5)).epsilon(1e-4));
  }
}

TEST_CASE("convergence of the fractional collision: halving the step, observed order near 2 - a (L1)") {
  // Table 1 fractional law. Documented in docs/numerics.md: at dt = t_c/100 halving the step
  // changes t_c and e by less than 3e-4 (relative); the observed order of t_c is about 2 - a.
  auto run = [](double a, double k, double c, int n) {
    TwoBody p;
    p.timeStep = 1e-4 / n;
    auto w = makeTwoBody(p, std::make_shared<FractionalLaw>(k, c, a));
    return firstCollision(*w, 1e-2);
  };
  const CollisionRecord r100 = run(0.3197, 5225, 0.297, 100), r200 = run(0.3197, 5225, 0.297, 200),
                        r400 = run(0.3197, 5225, 0.297, 400);
  const double d1 = r200.collisionalTime() - r100.collisionalTime(), d2 = r400.collisionalTime() - r200.collisionalTime();
  CHECK(std::abs(d1) < 3e-4 * r200.collisionalTime());
  CHECK(std::abs(r200.restitution() - r100.restitution()) < 3e-4 * r200.restitution());
  const double order = std::log2(d1 / d2);
  WARN("fractional a = 0.3197: t_c changes " << d1 << " then " << d2 << " s, observed order " << order);
  CHECK(order == Approx(2 - 0.3197).margin(0.25));

  // a = 0.7: the order falls with a, as the L1 scheme's 2 - a predicts.
  const CollisionRecord s100 = run(0.7, 5000, 0.1, 100), s200 = run(0.7, 5000, 0.1, 200), s400 = run(0.7, 5000, 0.1, 400);
  const double order07 = std::log2((s200.collisionalTime() - s100.collisionalTime()) /
                                   (s400.collisionalTime() - s200.collisionalTime()));
  WARN("fractional a = 0.7: observed order " << order07);
  CHECK(order07 == Approx(2 - 0.7).margin(0.25));
}

TEST_CASE("eq45 as written (A_l = zeta'(t_l)) converges at first order to the same limit as L1") {
  auto run = [](FractionalScheme scheme, int n) {
    TwoBody p;
    p.timeStep = 1e-4 / n;
    auto w = makeTwoBody(p, std::make_shared<FractionalLaw>(5225, 0.297, 0.3197, scheme));
    return firstCollision(*w, 1e-2).restitution();
  };
  const double p100 = run(FractionalScheme::Paper, 100), p200 = run(FractionalScheme::Paper, 200),
               p400 = run(FractionalScheme::Paper, 400);
  const double order = std::log2((p200 - p100) / (p400 - p200));
  WARN("paper scheme: e " << p100 << ", " << p200 << ", " << p400 << ", observed order " << order);
  CHECK(order == Approx(1.0).margin(0.2));
  // Richardson-extrapolated first-order limit agrees with the L1 result.
  CHECK(2 * p400 - p200 == Approx(run(FractionalScheme::L1, 400)).epsilon(2e-3));
}
