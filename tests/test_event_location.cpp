// The event engine locates the collisions of one step together: where each begins (Def. 1), what
// locating them costs as their number grows, and that re-stepping only the spheres near them
// changes no bit.
#include "SettlingLattice.hpp"
#include "engine/laws/LinearLaw.hpp"
#include "engine/world/World.hpp"

#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <map>

using namespace fracviz;

namespace {

// `pairs` head-on pairs far from each other, in free flight (no gravity), pair k touching at
// t_k = (2.2 + 0.05 k) dt: all inside the third step. Spheres of 1 mm at +-v along x.
struct StaggeredPairs {
  static constexpr double r = 1e-3, m = 1e-5, v = 0.1, dt = 1e-5;
  int pairs;
  World world;
  static double touching(int k) { return (2.2 + 0.05 * k) * dt; }
  explicit StaggeredPairs(int count) : pairs(count), world(build(count)) {}
  static World build(int count) {
    std::vector<Sphere> spheres;
    MotionState s;
    s.position.resize(3, 2 * count);
    s.velocity.resize(3, 2 * count);
    s.omega.setZero(3, 2 * count);
    for (int k = 0; k < count; ++k) {
      const double gap = 2 * v * touching(k), y = 0.01 * k;
      for (int side = 0; side < 2; ++side) {
        const int i = 2 * k + side;
        spheres.push_back(Sphere::solid(i + 1, r, m));
        const double sign = side == 0 ? -1 : 1;
        s.position.col(i) = Vec3(sign * (r + gap / 2), y, 0);
        s.velocity.col(i) = Vec3(-sign * v, 0, 0);
      }
    }
    auto law = std::make_shared<LinearLaw>(1e4, 0.01, false);
    WorldSettings settings;
    settings.timeStep = dt;
    return World(spheres, {}, s, Interactions{law, law}, settings);
  }
  // Each pair's located begin, by its first sphere's index / 2.
  std::map<int, double> begins() const {
    std::map<int, double> out;
    for (const ActiveCollision& c : world.active()) out[c.i / 2] = c.record.beginTime;
    return out;
  }
};

}  // namespace

TEST_CASE("several collisions in one step: each begins where free flight makes the pair touch") {
  StaggeredPairs scene(12);
  scene.world.advanceTo(4 * StaggeredPairs::dt);
  const std::map<int, double> begins = scene.begins();
  REQUIRE(begins.size() == 12);
  // Located to locateTolerance (1e-9) of the step; free flight is exact in RK4 up to rounding.
  for (const auto& [k, begin] : begins) {
    INFO("pair " << k);
    CHECK(std::abs(begin - StaggeredPairs::touching(k)) <= 2e-9 * StaggeredPairs::dt);
  }
  CHECK(scene.world.eventCount() == 12);
}

TEST_CASE("locating k collisions of one step costs about k searches, not k^2 / 2") {
  // The force evaluations for the step that holds the begins, per begin: one search of a few RK4
  // re-steps (4 evaluations each) for each, about 22. Located one by one as the step is split
  // (each sub-step locating all that are left), 3 begins would cost 44 each and 12 would cost 114.
  auto perBegin = [](int count) {
    StaggeredPairs scene(count);
    scene.world.advanceTo(2 * StaggeredPairs::dt);
    const std::size_t before = scene.world.evaluationCount();
    scene.world.advanceTo(3 * StaggeredPairs::dt);
    REQUIRE(scene.world.eventCount() == static_cast<std::size_t>(count));
    return static_cast<double>(scene.world.evaluationCount() - before) / count;
  };
  const double three = perBegin(3), twelve = perBegin(12);
  INFO("evaluations per begin: " << three << " for 3, " << twelve << " for 12");
  CHECK(twelve < 1.3 * three);
  CHECK(twelve < 100);
}

TEST_CASE("re-stepping only the spheres near the events gives the bits of re-stepping all of them") {
  // A settling packing of 64 spheres in a box: hundreds of begins and ends, many in the same step,
  // with and without friction (held contacts re-step everything; sliding ones need not).
  for (const bool friction : {false, true}) {
    INFO((friction ? "with friction" : "frictionless"));
    auto run = [&](bool near) {
      testing::Packing p = testing::lattice(4);
      const Interactions laws = testing::linearLaws(0.4, friction);
      WorldSettings settings;
      settings.timeStep = 1e-6;
      settings.gravity = Vec3(0, 0, -9.81);
      settings.nearResteps = near;
      World world(p.spheres, p.walls, p.state, laws, settings);
      world.advanceTo(150e-6);
      world.finish();
      return world;
    };
    const World near = run(true), all = run(false);
    REQUIRE(near.eventCount() > 100);
    CHECK(near.eventCount() == all.eventCount());
    CHECK(near.stepCount() == all.stepCount());
    CHECK(near.state().position == all.state().position);
    CHECK(near.state().velocity == all.state().velocity);
    CHECK(near.state().omega == all.state().omega);
    REQUIRE(near.log().size() == all.log().size());
    for (std::size_t k = 0; k < near.log().size(); ++k) {
      CHECK(std::bit_cast<std::uint64_t>(near.log()[k].beginTime) == std::bit_cast<std::uint64_t>(all.log()[k].beginTime));
      CHECK(std::bit_cast<std::uint64_t>(near.log()[k].endTime) == std::bit_cast<std::uint64_t>(all.log()[k].endTime));
    }
  }
}
