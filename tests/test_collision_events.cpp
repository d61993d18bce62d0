// The life of a collision: begin and end located inside the step (Defs. 1-2), closed forms of the
// linear and hysteretic laws, the paper's Table 1, the integrator's order, the re-contact rule.
#include "TwoBody.hpp"
#include "engine/laws/fractional/FractionalLaw.hpp"
#include "engine/laws/KuwabaraKonoLaw.hpp"
#include "engine/laws/LinearLaw.hpp"
#include "engine/laws/WaltonBraunLaw.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace fracviz;
using namespace fracviz::testing;

namespace {
constexpr double kPi = 3.14159265358979323846;
const double mEff = 7.06858e-6, v0 = 0.5;

struct Damped {  // m z'' + c z' + k z = 0, z(0) = 0, z'(0) = v0
  double k, c;
  double gamma() const { return c / (2 * mEff); }
  double omega() const { return std::sqrt(k / mEff - gamma() * gamma()); }
};
}  // namespace

TEST_CASE("linear law, overlap-zero end: t_c = pi / omega_d and e = exp(-gamma t_c) to 1e-6 at dt = t_c/50") {
  const Damped d{7316, 0.0979};
  const double tc = kPi / d.omega();
  TwoBody p;
  p.timeStep = tc / 50;
  auto w = makeTwoBody(p, std::make_shared<LinearLaw>(d.k, d.c, true));
  const CollisionRecord r = firstCollision(*w, 1e-3);
  CHECK(r.beginTime == Approx(p.gap / v0).epsilon(1e-9));  // free flight: located, not rounded to a step
  CHECK(r.end == EndCriterion::OverlapClosed);
  CHECK(r.collisionalTime() == Approx(tc).epsilon(1e-6));
  CHECK(r.restitution() == Approx(std::exp(-d.gamma() * tc)).epsilon(1e-6));
  CHECK(r.outcome == Outcome::Rebound);
  CHECK_FALSE(r.deformed);
}

TEST_CASE("linear law, zero-force end (eq25): t_e where k zeta + c zeta' = 0, residual overlap as the closed form") {
  const Damped d{5225, 0.0981};
  // zeta = v0/w e^(-g t) sin(w t); R = 0 where tan(w t) = -c w / (k - c g).
  const double te = (kPi - std::atan(d.c * d.omega() / (d.k - d.c * d.gamma()))) / d.omega();
  const double zetaEnd = v0 / d.omega() * std::exp(-d.gamma() * te) * std::sin(d.omega() * te);
  const double rateEnd = v0 * std::exp(-d.gamma() * te) *
                         (std::cos(d.omega() * te) - d.gamma() / d.omega() * std::sin(d.omega() * te));
  TwoBody p;
  p.timeStep = te / 50;
  auto w = makeTwoBody(p, std::make_shared<LinearLaw>(d.k, d.c, false));
  const CollisionRecord r = firstCollision(*w, 1e-3);
  CHECK(r.end == EndCriterion::ForceVanished);
  CHECK(r.deformed);
  CHECK(r.collisionalTime() == Approx(te).epsilon(1e-6));
  CHECK(r.residualOverlap == Approx(zetaEnd).epsilon(1e-5));
  CHECK(r.restitution() == Approx(-rateEnd / v0).epsilon(1e-6));
}

TEST_CASE("Walton-Braun closed forms: t_c = pi/2 (sqrt(m/k1) + sqrt(m/k2)), e = sqrt(k1/k2)") {
  const double k1 = 3924, k2 = 15697;
  TwoBody p;
  auto w = makeTwoBody(p, std::make_shared<WaltonBraunLaw>(k1, k2));
  const CollisionRecord r = firstCollision(*w, 1e-3);
  const double zetaMax = v0 * std::sqrt(mEff / k1);
  CHECK(r.end == EndCriterion::ForceVanished);
  CHECK(r.collisionalTime() == Approx(kPi / 2 * (std::sqrt(mEff / k1) + std::sqrt(mEff / k2))).epsilon(1e-6));
  CHECK(r.restitution() == Approx(std::sqrt(k1 / k2)).epsilon(1e-5));
  // The loading -> unloading kink is located as an event, so the peak is a committed point.
  CHECK(r.peakOverlap == Approx(zetaMax).epsilon(1e-6));
  CHECK(r.residualOverlap == Approx(zetaMax * (1 - k1 / k2)).epsilon(1e-6));
}

TEST_CASE("integrator order: the linear-law collision converges at fourth order") {
  const Damped d{7316, 0.0979};
  const double tc = kPi / d.omega(), e = std::exp(-d.gamma() * tc);
  double previous = 0;
  for (int n : {50, 100, 200}) {
    TwoBody p;
    p.timeStep = tc / n;
    auto w = makeTwoBody(p, std::make_shared<LinearLaw>(d.k, d.c, true));
    const CollisionRecord r = firstCollision(*w, 1e-3);
    const double error = std::abs(r.collisionalTime() / tc - 1) + std::abs(r.restitution() / e - 1);
    if (previous > 0) {
      const double order = std::log2(previous / error);
      WARN("integrator: t_c/" << n << " error " << error << ", observed order " << order);
      CHECK(order > 3.5);
      CHECK(order < 5.0);
    }
    previous = error;
  }
}

TEST_CASE("Table 1: each calibrated law gives t_c = 1e-4 s and e = 0.5 within 1 %") {
  struct Row { const char* name; std::shared_ptr<const NormalLaw> law; };
  const Row rows[] = {
      {"linear1", std::make_shared<LinearLaw>(7316, 0.0979, true)},
      {"linear2", std::make_shared<LinearLaw>(5225, 0.0981, false)},
      {"non-linear", std::make_shared<KuwabaraKonoLaw>(1392000, 33.885)},
      {"hysteretic", std::make_shared<WaltonBraunLaw>(3924, 15697)},
      {"fractional", std::make_shared<FractionalLaw>(5225, 0.297, 0.3197)},
  };
  std::map<std::string, CollisionRecord> got;
  for (const Row& row : rows) {
    TwoBody p;
    auto w = makeTwoBody(p, row.law);
    const CollisionRecord r = firstCollision(*w, 1e-3);
    INFO(row.name << ": t_c " << r.collisionalTime() << " e " << r.restitution() << " residual " << r.residualOverlap);
    CHECK(r.collisionalTime() == Approx(1e-4).epsilon(0.01));
    CHECK(r.restitution() == Approx(0.5).epsilon(0.01));
    got[row.name] = r;
  }
  // linear1: the force turns attractive before the overlap closes (the paper rejects it).
  CHECK(got["linear1"].minForce < -0.2 * got["linear1"].peakForce);
  CHECK(got["linear1"].end == EndCriterion::OverlapClosed);
  for (const char* name : {"linear2", "non-linear", "hysteretic", "fractional"}) {
    CHECK(got[name].end == EndCriterion::ForceVanished);
    CHECK(got[name].minForce > -1e-9 * got[name].peakForce);  // never attractive
  }
  // Residual overlap at t_e: hysteretic > fractional > non-linear > linear (the paper's Fig. 4 reading).
  CHECK(got["hysteretic"].residualOverlap > got["fractional"].residualOverlap);
  CHECK(got["fractional"].residualOverlap > got["non-linear"].residualOverlap);
  CHECK(got["non-linear"].residualOverlap > got["linear2"].residualOverlap);
  CHECK(got["linear2"].residualOverlap > 0);
}

TEST_CASE("re-contact: after an eq25 end the pair collides again only once the overlap passes the residual, "
          "and Walton-Braun reloads on k2") {
  // A sphere dropped slowly on a wall under gravity with the hysteretic law: the first collision
  // ends at R = 0 with the sphere indented by zeta0 = zeta_max (1 - k1/k2); gravity brings it back
  // before it leaves the wall. The re-contacts reload elastically on k2 from that plastic state, below
  // the first peak, and unload along the same line: they end where they began, force and overlap
  // vanishing together (eq24), and leave no further indentation.
  std::vector<Sphere> s{Sphere::solid(1, 3e-3, 1.41e-5)};
  MotionState st;
  st.position.setZero(3, 1);
  st.velocity.setZero(3, 1);
  st.omega.setZero(3, 1);
  st.position(2, 0) = 3e-3 + 1e-8;
  st.velocity(2, 0) = -2.5e-3;
  WorldSettings settings;
  settings.timeStep = 2e-6;
  settings.gravity = Vec3(0, 0, -9.81);
  const double k2 = 15697;
  auto law = std::make_shared<WaltonBraunLaw>(3924, k2);
  World world(s, {Wall{}}, st, Interactions{law, law}, settings);
  double lowest = 1;
  world.setObserver([&](const World& w, CommitKind) {
    lowest = std::min(lowest, w.walls()[0].distance(w.state().position.col(0)));
  });
  world.advanceTo(1.5e-3);
  const auto& log = world.log();
  REQUIRE(log.size() >= 3);
  CHECK(log[0].referenceOverlap == 0);
  CHECK(log[0].end == EndCriterion::ForceVanished);
  CHECK(log[0].residualOverlap == Approx(log[0].peakOverlap * (1 - 3924 / k2)).epsilon(1e-6));
  for (std::size_t k = 1; k < log.size(); ++k) {
    CAPTURE(k);
    CHECK(log[k].referenceOverlap == log[k - 1].residualOverlap);  // never separated in between
    CHECK(log[k].beginTime > log[k - 1].endTime);
    CHECK(log[k].peakOverlap > log[k].referenceOverlap);
    CHECK(log[k].peakOverlap < log[0].peakOverlap);
    // On k2 from the plastic state (on k1 it would be 3924 times the same overlap).
    CHECK(log[k].peakForce == Approx(k2 * (log[k].peakOverlap - log[k].referenceOverlap)).epsilon(1e-9));
    CHECK(log[k].end == EndCriterion::OverlapClosed);
    CHECK(log[k].residualOverlap == Approx(log[0].residualOverlap).epsilon(1e-6));
  }
  CHECK(lowest < 3e-3);  // the sphere stayed indented throughout
}

TEST_CASE("a collision that begins at t = 0 from touching bodies is located at t = 0") {
  TwoBody p;
  p.gap = 0;
  auto w = makeTwoBody(p, std::make_shared<LinearLaw>(7316, 0.0979, true));
  const CollisionRecord r = firstCollision(*w, 1e-3);
  CHECK(r.beginTime == 0.0);
  CHECK(r.normalVelocityBegin == Approx(v0));
}
