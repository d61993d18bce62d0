// 3D runs with several bodies: energy bookkeeping with elastic contacts, momentum in oblique and
// simultaneous (multiparticle) collisions.
#include "engine/laws/fractional/FractionalLaw.hpp"
#include "engine/laws/KuwabaraKonoLaw.hpp"
#include "engine/world/World.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace fracviz;

namespace {
MotionState stateOf(const std::vector<Vec3>& x, const std::vector<Vec3>& v) {
  MotionState s;
  const auto n = static_cast<Eigen::Index>(x.size());
  s.position.resize(3, n);
  s.velocity.resize(3, n);
  s.omega.setZero(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    s.position.col(i) = x[i];
    s.velocity.col(i) = v[i];
  }
  return s;
}

Wall wall(int id, Vec3 point, Vec3 normal) {
  Wall w;
  w.id = id;
  w.point = point;
  w.normal = normal;
  return w;
}
}  // namespace

// Nine spheres of 1 cm with random velocities in a box of 10 cm, elastic contacts (a = 0) of
// stiffness k, stepped at a fiftieth of a pair's collisional time.
struct ElasticBox {
  static constexpr double r = 0.01, rho = 2000, k = 1e4, L = 0.1;
  static constexpr double m = 4.0 / 3.0 * 3.14159265358979 * r * r * r * rho;
  World world = build();
  static World build() {
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<Sphere> spheres;
    std::vector<Vec3> x, v;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        spheres.push_back(Sphere::solid(static_cast<int>(spheres.size()) + 1, r, m));
        x.emplace_back(0.02 + 0.03 * i, 0.02 + 0.03 * j, 0.05 + 0.02 * u(rng));
        v.emplace_back(u(rng), u(rng), u(rng));
      }
    std::vector<Wall> walls;
    for (int axis = 0; axis < 3; ++axis) {
      walls.push_back(wall(2 * axis + 1, Vec3::Zero(), Vec3::Unit(axis)));
      walls.push_back(wall(2 * axis + 2, L * Vec3::Ones(), -Vec3::Unit(axis)));
    }
    auto law = std::make_shared<FractionalLaw>(k, 1.0, 0.0);
    WorldSettings settings;
    settings.timeStep = 3.14159265358979 * std::sqrt(0.5 * m / k) / 50;  // t_c(pair) / 50
    return World(spheres, walls, stateOf(x, v), Interactions{law, law}, settings);
  }
};

TEST_CASE("elastic contacts (a = 0) in a 3D box: kinetic + elastic energy conserved to 1e-6 over many collisions") {
  // docs/numerics.md: with dt = t_c/50 the energy error is below 1e-7 per collision.
  ElasticBox box;
  World& world = box.world;
  const double k = ElasticBox::k;
  auto energy = [&](const World& w) {
    double e = w.kineticEnergy();
    for (const ActiveCollision& c : w.active()) e += 0.5 * k * c.geometry.overlap * c.geometry.overlap;
    return e;
  };
  const double e0 = energy(world);
  double worst = 0;
  world.setObserver([&](const World& w, CommitKind) { worst = std::max(worst, std::abs(energy(w) / e0 - 1)); });
  world.advanceTo(0.5);
  const std::size_t collisions = world.log().size();
  WARN("elastic box: " << collisions << " collisions, " << world.stepCount() << " steps, worst energy drift " << worst);
  CHECK(collisions > 40);
  CHECK(worst < 1e-7 * static_cast<double>(collisions));
}

TEST_CASE("the log is in the order the collisions ended, and in order of id once the run is finished") {
  // A collision is numbered at its begin and logged at its end: in the box, a wall's (t_c 1.4 times
  // a pair's) often ends after a pair's that began later.
  ElasticBox box;
  box.world.advanceTo(0.5);
  const std::size_t ended = box.world.log().size();
  const std::size_t going = box.world.active().size();
  auto byId = [](const CollisionRecord& a, const CollisionRecord& b) { return a.id < b.id; };
  REQUIRE(ended > 40);
  REQUIRE_FALSE(std::is_sorted(box.world.log().begin(), box.world.log().end(), byId));
  for (std::size_t k = 1; k < ended; ++k) CHECK(box.world.log()[k - 1].endTime <= box.world.log()[k].endTime);
  box.world.finish();
  const CollisionLog& log = box.world.log();
  REQUIRE(log.size() == ended + going);
  for (std::size_t k = 0; k < log.size(); ++k) CHECK(log[k].id == static_cast<int>(k) + 1);  // each id once, in order
  CHECK(std::count_if(log.begin(), log.end(), [](const CollisionRecord& r) { return r.end == EndCriterion::Unfinished; }) ==
        static_cast<std::ptrdiff_t>(going));
}

TEST_CASE("oblique 3D collision of unequal spheres: momentum and angular momentum conserved") {
  const double ri = 0.01, rj = 0.007;
  auto run = [&](double dt, double& angularDrift) {
    std::vector<Sphere> spheres{Sphere::solid(1, ri, 8.4e-3), Sphere::solid(2, rj, 1.4e-3)};
    const std::vector<Vec3> x{Vec3(0, 0, 0), Vec3(0.03, 0.008, -0.004)};
    const std::vector<Vec3> v{Vec3(1.0, 0.1, 0.0), Vec3(-0.5, 0.0, 0.2)};
    auto law = std::make_shared<FractionalLaw>(1000, 1, 0.3);
    WorldSettings settings;
    settings.timeStep = dt;
    World world(spheres, {}, stateOf(x, v), Interactions{law, law}, settings);
    const Vec3 p0 = world.momentum(), l0 = world.angularMomentum();
    world.advanceTo(0.05);
    REQUIRE(world.log().size() == 1);
    CHECK(world.log()[0].outcome == Outcome::Rebound);
    CHECK((world.momentum() - p0).norm() < 1e-13 * p0.norm());
    CHECK(std::abs(world.state().velocity(1, 1)) > 1e-3);  // oblique: the velocities turned
    angularDrift = (world.angularMomentum() - l0).norm() / l0.norm();
  };
  // Linear momentum is a linear invariant that Runge-Kutta and Adams steps keep to round-off;
  // angular momentum is quadratic, kept to the integration error, which falls with the step.
  double coarse = 0, fine = 0;
  run(2e-5, coarse);
  run(1e-5, fine);
  WARN("oblique collision: relative angular momentum drift " << coarse << " (dt 2e-5), " << fine << " (dt 1e-5)");
  CHECK(coarse < 1e-7);
  CHECK(fine < coarse / 2);  // measured ratio 3.0: the order of the L1 force history, 2 - a
}

TEST_CASE("a multiparticle collision: one sphere strikes two touching ones at once, symmetrically") {
  const double r = 0.005, m = 1e-3;
  std::vector<Sphere> spheres{Sphere::solid(1, r, m), Sphere::solid(2, r, m), Sphere::solid(3, r, m)};
  const double s = 2 * r + 1e-5;  // 1 approaches along x; 2 and 3 sit at +-60 degrees in contact-free positions
  const std::vector<Vec3> x{Vec3(0, 0, 0), Vec3(s * 0.5 * std::sqrt(3.0), 0.5 * s, 0), Vec3(s * 0.5 * std::sqrt(3.0), -0.5 * s, 0)};
  const std::vector<Vec3> v{Vec3(0.4, 0, 0), Vec3::Zero(), Vec3::Zero()};
  auto law = std::make_shared<KuwabaraKonoLaw>(1e6, 10);
  WorldSettings settings;
  settings.timeStep = 1e-6;
  World world(spheres, {}, stateOf(x, v), Interactions{law, law}, settings);
  std::size_t simultaneous = 0;
  world.setObserver([&](const World& w, CommitKind) { simultaneous = std::max(simultaneous, w.active().size()); });
  const Vec3 p0 = world.momentum();
  world.advanceTo(5e-3);
  CHECK(simultaneous == 2);  // both contacts at once: eq22 sums them
  REQUIRE(world.log().size() >= 2);
  CHECK(world.log()[0].beginTime == Approx(world.log()[1].beginTime).epsilon(1e-9));
  CHECK((world.momentum() - p0).norm() < 1e-13 * p0.norm());
  const Eigen::Matrix3Xd& vel = world.state().velocity;
  CHECK(vel(0, 1) == Approx(vel(0, 2)).epsilon(1e-9));   // mirror symmetry about y = 0
  CHECK(vel(1, 1) == Approx(-vel(1, 2)).epsilon(1e-9));
  CHECK(std::abs(vel(1, 0)) < 1e-12);
  CHECK(world.kineticEnergy() < 0.5 * m * 0.16);  // a dissipative law lost energy
}
