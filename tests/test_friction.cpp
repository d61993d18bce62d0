// Friction on walls and between spheres: the sliding-to-rolling transition,
// torsion on a resting sphere, the bound of the two direction forms, momentum bookkeeping.
#include "engine/laws/fractional/FractionalLaw.hpp"
#include "engine/laws/LinearLaw.hpp"
#include "engine/world/World.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <set>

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

TEST_CASE("the vector form never exceeds mu N, eq36's per-component form reaches sqrt(2) mu N on a diagonal") {
  ContactGeometry g = sphereSphere(Vec3::Zero(), 0.01, Vec3(0.0199, 0, 0), 0.01);
  const ContactFrame frame = ContactFrame::atBegin(g.normal);
  FrictionParameters p = coulomb(0.5);
  const double N = 2.0;
  auto kinematics = [&](const Vec3& slip) {
    TangentialKinematics k;
    k.slip = slip;
    k.slipSpeed = slip.norm();
    k.lambda = std::numeric_limits<double>::infinity();  // no spin: F = 1
    return k;
  };
  std::mt19937 rng(1);
  std::normal_distribution<double> u(0.0, 1.0);
  double largest = 0;
  for (int n = 0; n < 1000; ++n) {
    Vec3 slip = u(rng) * frame.xi + u(rng) * frame.eta;
    largest = std::max(largest, torsionSliding(p, g, frame, kinematics(slip), N).force.norm());
  }
  CHECK(largest <= 0.5 * N * (1 + 1e-12));
  CHECK(largest > 0.99 * 0.5 * N);
  const Vec3 diagonal = 0.3 * (frame.xi + frame.eta);
  CHECK(torsionSliding(p, g, frame, kinematics(diagonal), N).force.norm() == Approx(0.5 * N));
  p.direction = FrictionDirection::PerComponent;
  CHECK(torsionSliding(p, g, frame, kinematics(diagonal), N).force.norm() == Approx(std::sqrt(2.0) * 0.5 * N));
  // ... and it depends on the frame: along a tangent axis it is mu N again.
  CHECK(torsionSliding(p, g, frame, kinematics(0.3 * frame.xi), N).force.norm() == Approx(0.5 * N));
}

TEST_CASE("an isolated frictional collision keeps momentum and angular momentum, energy only decreases") {
  // Two spinning spheres meet obliquely: torsion-sliding, then rolling, with a dissipative normal law.
  const double r = 0.01, m = 8.4e-3;
  MotionState s;
  s.position = Eigen::Matrix3Xd::Zero(3, 2);
  s.position.col(1) = Vec3(0.03, 0.009, 0.002);
  s.velocity = Eigen::Matrix3Xd::Zero(3, 2);
  s.velocity.col(0) = Vec3(0.8, 0.0, 0.0);
  s.velocity.col(1) = Vec3(-0.4, 0.1, 0.0);
  s.omega = Eigen::Matrix3Xd::Zero(3, 2);
  s.omega.col(0) = Vec3(0, 0, 30);
  s.omega.col(1) = Vec3(10, -20, 0);
  FrictionParameters p;
  p.staticCoefficient = 0.5;
  p.dynamicCoefficient = 0.4;
  p.velocityDecay = 5;
  auto law = std::make_shared<FractionalLaw>(2000, 1, 0.3);
  WorldSettings settings;
  settings.timeStep = 5e-6;
  World world({Sphere::solid(1, r, m), Sphere::solid(2, r, m)}, {}, s, Interactions{law, law, p, p}, settings);
  // Angular momentum about the centre of mass: orbital part plus the spins.
  auto angularMomentum = [&](const World& w) {
    const Vec3 com = 0.5 * (w.state().position.col(0) + w.state().position.col(1));
    Vec3 l = Vec3::Zero();
    for (int i = 0; i < 2; ++i)
      l += m * (Vec3(w.state().position.col(i)) - com).cross(Vec3(w.state().velocity.col(i))) +
           w.spheres()[i].inertia * Vec3(w.state().omega.col(i));
    return l;
  };
  const Vec3 p0 = world.momentum(), l0 = angularMomentum(world);
  const double e0 = world.kineticEnergy();
  std::set<FrictionState> seen;
  double lastFree = e0;
  bool energyRose = false;
  world.setObserver([&](const World& w, CommitKind) {
    for (const ActiveCollision& c : w.active()) seen.insert(c.friction);
    if (w.active().empty()) {  // between collisions no energy is stored in a contact
      energyRose = energyRose || w.kineticEnergy() > lastFree * (1 + 1e-12);
      lastFree = w.kineticEnergy();
    }
  });
  world.advanceTo(0.02);
  REQUIRE(world.log().size() == 1);
  CHECK(seen.count(FrictionState::Sliding) == 1);
  CHECK((world.momentum() - p0).norm() < 1e-12 * p0.norm());
  const double drift = (angularMomentum(world) - l0).norm() / l0.norm();
  WARN("frictional collision: angular momentum drift " << drift << ", energy " << e0 << " -> " << world.kineticEnergy());
  CHECK(drift < 1e-6);
  CHECK_FALSE(energyRose);
  CHECK(world.kineticEnergy() < e0);
}

TEST_CASE("rolling resistance decelerates a rolling sphere at lever w N / (7/5 m r), stops it without reversal, then it is static") {
  const OnWall setup;
  FrictionParameters p = coulomb(0.5);
  p.rollingLever = 0.5;
  const double v0 = 0.01;
  auto world = setup.make(Vec3(v0, 0, 0), Vec3(0, v0 / setup.r, 0), p);  // rolling from the start
  bool reversed = false, rolled = false;
  FrictionState last = FrictionState::None;
  world->setObserver([&](const World& w, CommitKind) {
    reversed = reversed || w.state().omega(1, 0) < -1e-9 || w.state().velocity(0, 0) < -1e-9;
    if (!w.active().empty()) {
      last = w.active()[0].friction;
      rolled = rolled || last == FrictionState::Rolling;
    }
  });
  world->advanceTo(0.05);
  REQUIRE(world->active().size() == 1);
  const double w = world->active()[0].geometry.width, N = world->active()[0].force;
  const double expected = p.rollingLever * w * N / (1.4 * setup.m * setup.r);
  const double t1 = world->time(), v1 = world->state().velocity(0, 0);
  world->advanceTo(0.1);
  const double measured = (v1 - world->state().velocity(0, 0)) / (world->time() - t1);
  INFO("deceleration " << measured << " m/s^2, expected " << expected);
  CHECK(measured == Approx(expected).epsilon(0.02));
  world->advanceTo(1.5 * v0 / expected);
  INFO("t = " << world->time() << ", state " << toString(last));
  CHECK(rolled);
  CHECK_FALSE(reversed);
  CHECK(last == FrictionState::Static);
  CHECK(std::abs(world->state().omega(1, 0)) * setup.r < 1e-4);  // at rest within eq47's ramp
  CHECK(world->state().velocity(0, 0) < 1e-4);
}

namespace {
// A sphere resting on a plane tilted by theta about y, released from rest: returns its acceleration
// along the slope (measured between 20 and 60 ms) and its friction state at the end.
std::pair<double, FrictionState> onIncline(double theta, double mu) {
  const OnWall setup;
  const Vec3 n(std::sin(theta), 0, std::cos(theta));
  Wall plane;
  plane.normal = n;
  MotionState s;
  s.position = setup.r * n;
  s.velocity = Eigen::Matrix3Xd::Zero(3, 1);
  s.omega = Eigen::Matrix3Xd::Zero(3, 1);
  WorldSettings settings;
  settings.timeStep = 5e-6;
  settings.gravity = Vec3(0, 0, -setup.g);
  auto law = std::make_shared<LinearLaw>(setup.k, 2 * std::sqrt(setup.m * setup.k), false);
  FrictionParameters p = coulomb(mu);
  World world({Sphere::solid(1, setup.r, setup.m)}, {plane}, std::move(s), Interactions{law, law, p, p}, settings);
  const Vec3 downhill(std::cos(theta), 0, -std::sin(theta));
  world.advanceTo(0.02);
  const double v1 = Vec3(world.state().velocity.col(0)).dot(downhill), t1 = world.time();
  world.advanceTo(0.06);
  const double a = (Vec3(world.state().velocity.col(0)).dot(downhill) - v1) / (world.time() - t1);
  return {a, world.active().empty() ? FrictionState::None : world.active()[0].friction};
}
}  // namespace

TEST_CASE("on an incline a sphere rolls at 5/7 g sin(theta) below tan(theta) = 7/2 mu, and slides at g (sin - mu cos) above") {
  const double g = 9.81;
  const double gentle = 10 * 3.14159265358979 / 180, steep = 30 * 3.14159265358979 / 180;
  const auto [rolling, rollingState] = onIncline(gentle, 0.5);  // tan 10 deg = 0.18 < 1.75
  INFO("gentle slope: " << rolling << " m/s^2, state " << toString(rollingState));
  CHECK(rolling == Approx(5.0 / 7.0 * g * std::sin(gentle)).epsilon(0.01));
  CHECK(rollingState == FrictionState::Rolling);
  const auto [sliding, slidingState] = onIncline(steep, 0.1);  // tan 30 deg = 0.58 > 0.35
  INFO("steep slope: " << sliding << " m/s^2, state " << toString(slidingState));
  CHECK(sliding == Approx(g * (std::sin(steep) - 0.1 * std::cos(steep))).epsilon(0.01));
  CHECK(slidingState == FrictionState::Sliding);
}
