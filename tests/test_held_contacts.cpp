// Held (rolling and static) contacts solved together (engine/friction/RollingConstraint.hpp): a
// sphere with several of them gets its forces whatever order the engine meets them in, and a
// frictional pile comes to rest and stays there with the forces statics gives.
#include "SettlingLattice.hpp"

#include "engine/packing/PackingWorld.hpp"
#include "engine/world/World.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

using namespace fracviz;

namespace {

constexpr double pi = std::numbers::pi;
constexpr double radius = 1.5e-3, density = 2500, g = 9.81;
const double mass = 4.0 / 3.0 * pi * radius * radius * radius * density;

using Scene = fracviz::testing::Packing;

// The same spheres listed last to first.
Scene reversed(const Scene& s) {
  Scene r = s;
  const auto n = static_cast<Eigen::Index>(s.spheres.size());
  for (Eigen::Index k = 0; k < n; ++k) {
    r.spheres[static_cast<std::size_t>(k)] = s.spheres[static_cast<std::size_t>(n - 1 - k)];
    r.state.position.col(k) = s.state.position.col(n - 1 - k);
    r.state.velocity.col(k) = s.state.velocity.col(n - 1 - k);
  }
  return r;
}

// Three spheres on a floor at the corners of a triangle, a hair apart, and a fourth on top of
// them, a hair above: under gravity the top one wedges the others apart until friction holds them.
Scene pyramid() {
  Scene s;
  const double side = 2 * radius * (1 + 1e-3), fromAxis = side / std::sqrt(3.0);
  s.state.position.resize(3, 4);
  s.state.velocity.setZero(3, 4);
  s.state.omega.setZero(3, 4);
  for (int k = 0; k < 3; ++k) {
    const double angle = 2 * pi * k / 3;
    s.state.position.col(k) = Vec3(fromAxis * std::cos(angle), fromAxis * std::sin(angle), radius * (1 + 1e-4));
  }
  const double apart = 2 * radius * (1 + 1e-4);
  s.state.position.col(3) = Vec3(0, 0, radius + std::sqrt(apart * apart - fromAxis * fromAxis));
  for (int k = 0; k < 4; ++k) s.spheres.push_back(Sphere::solid(k + 1, radius, mass));
  s.walls.push_back(Wall{1, Vec3::Zero(), Vec3::UnitZ()});
  return s;
}

std::unique_ptr<Simulation> build(const Scene& s, const Interactions& laws, bool event, double timeStep) {
  if (event) {
    WorldSettings ws;
    ws.timeStep = timeStep;
    ws.gravity = Vec3(0, 0, -g);
    return std::make_unique<World>(s.spheres, s.walls, s.state, laws, ws);
  }
  PackingSettings ps;
  ps.timeStep = timeStep;
  ps.gravity = Vec3(0, 0, -g);
  return std::make_unique<PackingWorld>(s.spheres, s.walls, s.state, laws, ps);
}

void advance(Simulation& sim, double until) {
  while (sim.time() < until - 1e-12) sim.step();
}

}  // namespace

TEST_CASE("held contacts: a settling frictional packing moves the same with its spheres listed in reverse",
          "[friction][held]") {
  // 64 spheres settling in a closed box: they slide, roll and stick against each other and the walls.
  const Scene forward = fracviz::testing::lattice(4, radius, 1e-5, 5e-3, 11), backward = reversed(forward);
  const Interactions laws = fracviz::testing::linearLaws(0.4, true);
  PackingSettings ps;
  ps.timeStep = 1e-6;
  ps.gravity = Vec3(0, 0, -g);
  PackingWorld a(forward.spheres, forward.walls, forward.state, laws, ps),
      b(backward.spheres, backward.walls, backward.state, laws, ps);
  std::size_t held = 0, several = 0;  // held contacts, and steps with a sphere holding two or more
  for (int step = 0; step < 3000; ++step) {
    a.step();
    b.step();
    std::vector<int> perSphere(forward.spheres.size(), 0);
    for (const ContactView& c : a.contacts()) {
      if (c.friction != FrictionState::Rolling && c.friction != FrictionState::Static) continue;
      ++held;
      ++perSphere[static_cast<std::size_t>(c.i)];
      if (!c.record.withWall) ++perSphere[static_cast<std::size_t>(c.j)];
    }
    if (*std::max_element(perSphere.begin(), perSphere.end()) >= 2) ++several;
  }
  const auto n = static_cast<Eigen::Index>(forward.spheres.size());
  double position = 0, velocity = 0, spin = 0, speed = 0;
  for (Eigen::Index k = 0; k < n; ++k) {
    position = std::max(position, (a.state().position.col(k) - b.state().position.col(n - 1 - k)).norm());
    velocity = std::max(velocity, (a.state().velocity.col(k) - b.state().velocity.col(n - 1 - k)).norm());
    spin = std::max(spin, (a.state().omega.col(k) - b.state().omega.col(n - 1 - k)).norm());
    speed = std::max(speed, a.state().velocity.col(k).norm());
  }
  CAPTURE(held, several, position, velocity, spin, speed, a.log().size());
  REQUIRE(several > 1000);  // spheres with several held contacts at once, most of the run
  // Only the order of the sums differs. Measured: 8e-16 m, 7e-12 m/s, 6e-9 rad/s. With the contacts
  // held one after the other, each given the ones before it, the order moved the spheres by 1.0e-7
  // m, their velocities by 6.4e-5 m/s and their spins by 0.064 rad/s.
  CHECK(position < 1e-12);
  CHECK(velocity < 1e-9);
  CHECK(spin < 1e-6);
  CHECK(a.log().size() == b.log().size());
}

TEST_CASE("held contacts: a pyramid of four frictional spheres comes to rest with statics' floor friction, on both "
          "engines",
          "[friction][held]") {
  const bool event = GENERATE(false, true);
  CAPTURE(event ? "event" : "packing");
  // Overdamped (1.5 x critical against the floor): the pile settles without bouncing.
  Interactions laws = fracviz::testing::linearLaws(1.5 * 2 * std::sqrt(1e5 * mass), true);
  // Without rolling resistance (a static torque of its own) the statics below are determined.
  laws.sphereFriction.rollingLever = laws.wallFriction.rollingLever = 0;
  const std::unique_ptr<Simulation> sim = build(pyramid(), laws, event, 1e-6);
  advance(*sim, 0.02);
  const Eigen::Matrix3Xd settled = sim->state().position;
  advance(*sim, 0.04);
  const double crept = (sim->state().position - settled).colwise().norm().maxCoeff();
  const double speed = sim->state().velocity.colwise().norm().maxCoeff();
  const std::vector<ContactView> contacts = sim->contacts();
  REQUIRE(contacts.size() == 6);  // three on the floor, three with the top sphere
  // Each base sphere: its floor friction F and the top contact's tangential force t balance its
  // torque, F l_f = t l_t with l the lengths of the branch vectors, and with the top's push P along
  // the line of centres, at phi from the vertical, its horizontal forces:
  // |F| = P sin(phi) / (1 + l_f / l_t cos(phi)).
  for (int base = 0; base < 3; ++base) {
    const ContactView* floor = nullptr;
    const ContactView* top = nullptr;
    for (const ContactView& c : contacts) {
      if (c.i != base && c.j != base) continue;
      CHECK((c.friction == FrictionState::Static || c.friction == FrictionState::Rolling));
      (c.record.withWall ? floor : top) = &c;
    }
    REQUIRE(floor);
    REQUIRE(top);
    const double phi = std::acos(std::abs(top->geometry.normal.z()));
    const double floorLever = floor->geometry.branchI.norm(),
                 topLever = (top->i == base ? top->geometry.branchI : top->geometry.branchJ).norm();
    const double expected = top->force * std::sin(phi) / (1 + floorLever / topLever * std::cos(phi));
    CAPTURE(base, phi, top->force, floor->force, floor->tangentialForce.norm(), top->tangentialForce.norm(), expected);
    // Measured: to 1e-10 (packing engine) and 7e-9 (event engine).
    CHECK(floor->tangentialForce.norm() == Approx(expected).epsilon(2e-8));
    CHECK(top->tangentialForce.norm() == Approx(expected * floorLever / topLever).epsilon(2e-8));
    CHECK(floor->tangentialForce.norm() < 0.5 * floor->force);  // held: below mu_s N
  }
  CAPTURE(crept, speed, sim->time(), sim->stepCount());
  // Measured: 1e-20 m and 1e-13 m/s (packing engine), 5e-16 m and 4e-11 m/s (event engine). Solved
  // together but each from zero rather than from its force of the last step, every step leaves a
  // slip of about dt g: the packing engine's pile then creeps by 1.9e-7 m in these 20 ms, at 9e-6
  // m/s. Held one after the other, each given the ones before it, by 4.1e-8 m at 2e-6 m/s, and its
  // forces were off statics' by up to 7e-5.
  CHECK(crept < 1e-12);
  CHECK(speed < 1e-10);
}
