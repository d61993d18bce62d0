// Friction on walls and between spheres (issue 4 physics): the sliding-to-rolling transition,
// torsion on a resting sphere, the bound of the two direction forms, momentum bookkeeping.
#include "engine/LinearLaw.hpp"
#include "engine/World.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace fracviz;

namespace {
// A sphere (r = 1 cm, rho = 2000) touching the plane z = 0 under gravity, with a critically
// damped linear normal law stiff enough that it settles in ~1e-4 s.
struct OnWall {
  double r = 0.01, m = 4.0 / 3.0 * 3.14159265358979 * 1e-6 * 2000;
  double k = 1e6;
  double g = 9.81;
  std::unique_ptr<World> make(const Vec3& v, const Vec3& w, FrictionParameters friction) const {
    MotionState s;
    s.position = Eigen::Matrix3Xd::Zero(3, 1);
    s.position(2, 0) = r;
    s.velocity = v;
    s.omega = w;
    WorldSettings settings;
    settings.timeStep = 5e-6;
    settings.gravity = Vec3(0, 0, -g);
    auto law = std::make_shared<LinearLaw>(k, 2 * std::sqrt(m * k), false);
    Interactions laws{law, law, friction, friction};
    return std::make_unique<World>(std::vector<Sphere>{Sphere::solid(1, r, m)}, std::vector<Wall>{Wall{}},
                                   std::move(s), laws, settings);
  }
};

FrictionParameters coulomb(double mu) {
  FrictionParameters p;
  p.staticCoefficient = p.dynamicCoefficient = mu;
  p.rollingLever = 0;  // no rolling resistance: the classical result
  return p;
}
}  // namespace

TEST_CASE("a sphere launched sliding on a wall starts to roll at t = 2 v0 / (7 mu g) with v = 5 v0 / 7") {
  const OnWall setup;
  const double v0 = 1.0, mu = 0.3;
  auto world = setup.make(Vec3(v0, 0, 0), Vec3::Zero(), coulomb(mu));
  double rollingAt = -1, speedAt = 0;
  world->setObserver([&](const World& w, CommitKind) {
    if (rollingAt < 0 && !w.active().empty() && w.active()[0].friction == FrictionState::Rolling) {
      rollingAt = w.time();
      speedAt = w.state().velocity(0, 0);
    }
  });
  world->advanceTo(0.15);
  const double expected = 2 * v0 / (7 * mu * setup.g);
  INFO("rolling from t = " << rollingAt << " s (expected " << expected << "), v = " << speedAt);
  CHECK(rollingAt == Approx(expected).epsilon(0.01));
  CHECK(speedAt == Approx(5 * v0 / 7).epsilon(0.01));
  // Rolling without resistance keeps v = w r and the speed.
  CHECK(world->state().velocity(0, 0) == Approx(5 * v0 / 7).epsilon(0.01));
  CHECK(world->state().omega(1, 0) * setup.r == Approx(world->state().velocity(0, 0)).epsilon(1e-3));
}

TEST_CASE("a sphere spinning on a wall loses spin at the rate of the torsion torque (2/3) a mu N, and stops") {
  const OnWall setup;
  const double mu = 0.4, w0 = 20.0;
  auto world = setup.make(Vec3::Zero(), Vec3(0, 0, w0), coulomb(mu));
  world->advanceTo(0.01);  // settled on the wall, spinning
  REQUIRE(world->active().size() == 1);
  const double a = 0.5 * world->active()[0].geometry.width;
  const double N = setup.m * setup.g;
  const double rate = (2.0 / 3.0) * a * mu * N / (0.4 * setup.m * setup.r * setup.r);
  const double t1 = world->time(), w1 = world->state().omega(2, 0);
  world->advanceTo(t1 + 0.02);
  const double measured = (w1 - world->state().omega(2, 0)) / (world->time() - t1);
  INFO("contact radius " << a << " m, spin-down " << measured << " rad/s^2, expected " << rate);
  CHECK(measured == Approx(rate).epsilon(0.02));
  world->advanceTo(t1 + 1.2 * w1 / rate);
  CHECK(std::abs(world->state().omega(2, 0)) * a < 2 * 1e-4);  // stopped (within eq47's ramp)
}
