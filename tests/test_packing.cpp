// The packing engine (engine/packing/PackingWorld.hpp): its neighbour list, its per-contact event location,
// its collisions against closed forms and against the event-located World, and its threads.
#include "AllocationCount.hpp"
#include "SettlingLattice.hpp"
#include "TwoBody.hpp"

#include "engine/events/DriftCrossing.hpp"
#include "engine/laws/fractional/FixedStepMemory.hpp"
#include "engine/laws/fractional/FractionalLaw.hpp"
#include "engine/laws/LinearLaw.hpp"
#include "engine/packing/NeighbourList.hpp"
#include "engine/packing/PackingWorld.hpp"
#include "engine/core/StateArchive.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <tuple>

using namespace fracviz;

namespace {

constexpr double pi = std::numbers::pi;
using fracviz::testing::lattice;
using fracviz::testing::Packing;

PackingWorld packingOf(const World& w, std::shared_ptr<const NormalLaw> law, double timeStep, int threads = 1) {
  PackingSettings s;
  s.timeStep = timeStep;
  s.gravity = w.settings().gravity;
  s.threads = threads;
  return PackingWorld(w.spheres(), w.walls(), w.state(), Interactions{law, law}, s);
}

PackingWorld settle(const Packing& p, int threads, double skin, std::shared_ptr<const NormalLaw> law = nullptr,
                    bool collisionLog = true) {
  if (!law) law = std::make_shared<LinearLaw>(1e5, 0.4, false);
  PackingSettings s;
  s.collisionLog = collisionLog;
  s.timeStep = 1e-6;
  s.gravity = Vec3(0, 0, -9.81);
  s.threads = threads;
  s.skin = skin;
  return PackingWorld(p.spheres, p.walls, p.state, Interactions{law, law}, s);
}

void requireSameLog(const CollisionLog& a, const CollisionLog& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    INFO("collision " << k);
    REQUIRE(a[k].first == b[k].first);
    REQUIRE(a[k].second == b[k].second);
    REQUIRE(a[k].withWall == b[k].withWall);
    REQUIRE(a[k].beginTime == b[k].beginTime);
    REQUIRE(a[k].endTime == b[k].endTime);
    REQUIRE(a[k].end == b[k].end);
    REQUIRE(a[k].peakForce == b[k].peakForce);
  }
}

}  // namespace

TEST_CASE("the neighbour list holds exactly the pairs and walls within reach plus the skin", "[packing]") {
  std::mt19937_64 random(11);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * static_cast<double>(random() >> 11) * 0x1p-53; };
  const int n = 600;
  Eigen::Matrix3Xd x(3, n);
  std::vector<double> radius(n);
  for (int i = 0; i < n; ++i) {
    x.col(i) = Vec3(uniform(0, 0.05), uniform(0, 0.05), uniform(0, 0.02));
    radius[static_cast<std::size_t>(i)] = uniform(5e-4, 2e-3);
  }
  x.col(n - 1) = Vec3(3.0, -2.0, 1.0);  // far from the rest: the grid must not grow with it
  {  // nor overflow: two spheres 1.6e308 m apart (the extent is inf in doubles)
    NeighbourList far(1e-3);
    Eigen::Matrix3Xd apart(3, 3);
    apart << -8e307, 8e307, 0, 0, 0, 0, 0, 0, 1e-3;
    far.build(apart, {1e-3, 1e-3, 1e-3}, {});
    REQUIRE(far.pairCount() == 0);
  }
  const std::vector<Wall> walls{Wall{1, Vec3::Zero(), Vec3::UnitZ()}, Wall{2, Vec3(0.05, 0, 0), -Vec3::UnitX()}};
  const double skin = 3e-4;
  for (int threads : {1, 2}) {
    NeighbourList list(skin, threads);
    list.build(x, radius, walls);
    std::set<std::pair<int, int>> expected, found;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const double reach = radius[static_cast<std::size_t>(i)] + radius[static_cast<std::size_t>(j)] + skin;
        if ((x.col(j) - x.col(i)).squaredNorm() < reach * reach) expected.emplace(i, j);
      }
    std::size_t walled = 0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
      int previous = -1;
      for (std::size_t e = list.first(i); e < list.first(i + 1); ++e) {
        REQUIRE(list.partner(e) > previous);  // increasing partners, all > i
        previous = list.partner(e);
        found.emplace(static_cast<int>(i), list.partner(e));
      }
      REQUIRE(previous != static_cast<int>(i));
      for (std::size_t e = list.firstWall(i); e < list.firstWall(i + 1); ++e) {
        const Wall& w = walls[static_cast<std::size_t>(list.wall(e))];
        REQUIRE(w.distance(x.col(static_cast<Eigen::Index>(i))) < radius[i] + skin);
        ++walled;
      }
      // The transposed rows: exactly the entries whose partner is i.
      for (std::size_t k = list.firstIncoming(i); k < list.firstIncoming(i + 1); ++k)
        REQUIRE(list.partner(list.incoming(k)) == static_cast<int>(i));
    }
    std::size_t nearWalls = 0;
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i)
      for (const Wall& w : walls) nearWalls += w.distance(x.col(static_cast<Eigen::Index>(i))) < radius[i] + skin ? 1 : 0;
    REQUIRE(expected.size() > 100);
    REQUIRE(found == expected);
    REQUIRE(list.firstIncoming(static_cast<std::size_t>(n)) == list.pairCount());
    REQUIRE(walled == nearWalls);
    REQUIRE(walled > 10);
    // Stale once a sphere has moved more than half the skin, not before.
    Eigen::Matrix3Xd moved = x;
    moved(0, 5) += 0.49 * skin;
    REQUIRE_FALSE(list.stale(moved));
    moved(0, 5) += 0.02 * skin;
    REQUIRE(list.stale(moved));
    moved(0, 5) = std::nan("");
    REQUIRE(list.stale(moved));
    REQUIRE_THROWS_WITH(list.build(moved, radius, walls), "the position of sphere index 5 became non-finite");
  }
}

TEST_CASE("a drift crossing is the exact root of the pair's straight-line motion", "[packing]") {
  // j approaches i head-on at 2 m/s plus a sideways 1 m/s; the drift ends with |d| = reach - 1e-7.
  const Vec3 u(-2.0, 1.0, 0.0);
  const double reach = 3e-3, h = 1e-6;
  const double s0 = 0.37 * h;  // the true crossing, 0.37 h before the step's end
  // d(s) = d - s u must have |d(s0)| = reach: start from the crossing point and drift on.
  const Vec3 atCrossing = reach * Vec3(1, 0.2, 0).normalized();
  const Vec3 d = atCrossing + s0 * u;
  REQUIRE(d.norm() < reach);
  CHECK(std::abs(pairCrossing(d, u, reach, h) - s0) < 1e-15 * h * 1e3);
  // Outside now, inside at the start: the overlap closed (eq24) at the latest crossing.
  const Vec3 receding = -u;
  const Vec3 dOut = atCrossing + s0 * receding;
  REQUIRE(dOut.norm() > reach);
  CHECK(std::abs(pairCrossing(dOut, receding, reach, h) - s0) < 1e-12 * h);
  // No relative motion: the start. A crossing outside the step is clamped to it.
  CHECK(pairCrossing(d, Vec3::Zero(), reach, h) == h);
  CHECK(pairCrossing(atCrossing + 3 * h * u, u, reach, h) == h);
  CHECK(wallCrossing(2e-7, 0.5, h) == Approx(4e-7).epsilon(1e-14));
  CHECK(wallCrossing(-1e-7, -0.5, h) == Approx(2e-7).epsilon(1e-14));
  CHECK(interpolatedCrossing(3.0, -1.0, h) == Approx(0.25 * h).epsilon(1e-14));
}

TEST_CASE("packing: a head-on linear collision begins where the drift says and matches the closed form",
          "[packing]") {
  // linear1 (tension allowed: it ends where the overlap closes): t_c = pi / omega_d,
  // e = exp(-zeta pi / sqrt(1 - zeta^2)) for the oscillator m_eff zeta'' + c zeta' + k zeta = 0.
  testing::TwoBody setup;
  const double k = 1e5, c = 0.2;
  const double omega = std::sqrt(k / setup.effectiveMass), zeta = c / (2 * std::sqrt(k * setup.effectiveMass));
  const double tc = pi / (omega * std::sqrt(1 - zeta * zeta)), e = std::exp(-zeta * pi / std::sqrt(1 - zeta * zeta));
  const auto law = std::make_shared<LinearLaw>(k, c, true);
  std::vector<double> timeError, restitutionError;
  for (double h : {tc / 400, tc / 800, tc / 1600}) {
    setup.timeStep = h;
    const auto world = testing::makeTwoBody(setup, law);
    PackingWorld packing = packingOf(*world, law, h);
    const CollisionRecord r = testing::firstCollision(packing, 10 * tc);
    INFO("h = " << h);
    REQUIRE(r.end == EndCriterion::OverlapClosed);
    REQUIRE(r.outcome == Outcome::Rebound);
    // Nothing acts before the contact, so the drift is the true motion: t_b = gap / v to rounding,
    // although it falls inside a step.
    // The bound: the rounding of the positions' sums, one unit in the last place (of x ~ 6e-3 m) per step.
    const double steps = r.beginTime / h, ulp = std::nextafter(6e-3, 1.0) - 6e-3;
    CAPTURE(r.beginTime - setup.gap / setup.impactSpeed, steps * ulp / setup.impactSpeed);
    CHECK(std::abs(r.beginTime - setup.gap / setup.impactSpeed) < steps * ulp / setup.impactSpeed);
    CHECK(std::fmod(r.beginTime, h) > 0.01 * h);
    timeError.push_back(r.collisionalTime() / tc - 1);
    restitutionError.push_back(r.restitution() / e - 1);
  }
  // Velocity Verlet samples the damping at the half-step velocity, half a step late: the time and
  // the restitution converge at first order in h (each halving of h halves the error), from below
  // 1e-3 at 400 steps per collision.
  CAPTURE(timeError, restitutionError);
  for (const auto* error : {&timeError, &restitutionError}) {
    CHECK(std::abs((*error)[0]) < 1e-3);
    CHECK((*error)[1] / (*error)[0] == Approx(0.5).margin(0.02));
    CHECK((*error)[2] / (*error)[1] == Approx(0.5).margin(0.02));
  }
}

TEST_CASE("packing: two threads give the same packing bit for bit, and so does a list rebuilt 100 times",
          "[packing]") {
  const Packing p = lattice(8);  // 512 spheres settling in a box: contacts begin and end every step
  // The spheres start 30 nm apart and jam at once: a 20 nm skin rebuilds every few steps.
  PackingWorld one = settle(p, 1, 3e-4), two = settle(p, 2, 3e-4), rebuilt = settle(p, 1, 2e-8),
               unlogged = settle(p, 2, 3e-4, nullptr, false), skewed = settle(p, 2, 3e-4);
  REQUIRE(two.threads() == 2);  // the engine is built with OpenMP
  // skewed: its threads' blocks driven far from their speed, now one way, now the other, by a busy
  // second fed to one thread before each step (BalancedBlocks): the shares reach 0.12 / 0.88.
  double smallest[2] = {1, 1};
  for (int s = 0; s < 400; ++s) {
    one.step();
    two.step();
    rebuilt.step();
    unlogged.step();
    skewed.blocks().record((s / 80) % 2, 1.0);
    skewed.step();
    for (int t = 0; t < 2; ++t) smallest[t] = std::min(smallest[t], skewed.blocks().shares()[static_cast<std::size_t>(t)]);
  }
  CHECK(smallest[0] < 0.13);
  CHECK(smallest[1] < 0.13);
  INFO("collisions ended: " << one.log().size() << ", in progress: " << one.contactCount() << " + "
                            << one.wallContactCount() << " with walls, list builds " << rebuilt.neighbours().builds());
  REQUIRE(one.log().size() > 1000);
  REQUIRE(one.contactCount() > 300);
  REQUIRE(one.wallContactCount() > 20);
  // The small skin rebuilds the list every few steps, carrying every collision (its history,
  // its residual overlap) to its new entry; the summation order does not depend on the list.
  REQUIRE(rebuilt.neighbours().builds() > 100);
  REQUIRE(one.neighbours().builds() == 1);
  for (const PackingWorld* other : {&two, &rebuilt, &skewed}) {
    REQUIRE(other->state().position == one.state().position);
    REQUIRE(other->state().velocity == one.state().velocity);
    REQUIRE(other->contactCount() == one.contactCount());
    requireSameLog(other->log(), one.log());
  }
  // Without the collision log the motion is the same and the ends are counted.
  REQUIRE(unlogged.state().position == one.state().position);
  REQUIRE(unlogged.log().empty());
  REQUIRE(unlogged.endedCount() == one.log().size());
  REQUIRE(one.endedCount() == one.log().size());
  // Momentum: the walls and gravity are the only external forces, and both are accounted for:
  // with walls removed the total momentum changes by M g t exactly (checked below on a free cloud).
  Packing cloud = lattice(4, 1.5e-3, 1e-5, 0.2);
  cloud.walls.clear();
  PackingWorld free = settle(cloud, 2, 3e-4);
  const Vec3 before = free.momentum();
  double mass = 0;
  for (const Sphere& s : cloud.spheres) mass += s.mass;
  for (int s = 0; s < 300; ++s) free.step();
  REQUIRE(free.log().size() > 10);
  const Vec3 expected = before + mass * Vec3(0, 0, -9.81) * free.time();
  CHECK((free.momentum() - expected).norm() < 1e-12 * mass * 0.2);
}

TEST_CASE("packing: a sphere dropped on a wall and a fractional head-on collision agree with the event-located World",
          "[packing]") {
  SECTION("linear2 (R >= 0) against a wall under gravity") {
    testing::TwoBody setup;
    setup.withWall = true;
    setup.effectiveMass = 3.5e-5;
    setup.impactSpeed = 0.3;
    setup.timeStep = 1e-7;
    const auto law = std::make_shared<LinearLaw>(1e5, 0.4, false);
    const auto world = testing::makeTwoBody(setup, law);
    const CollisionRecord exact = testing::firstCollision(*world, 1e-2);
    PackingWorld packing = packingOf(*testing::makeTwoBody(setup, law), law, setup.timeStep);
    const CollisionRecord fixed = testing::firstCollision(packing, 1e-2);
    REQUIRE(exact.end == EndCriterion::ForceVanished);
    REQUIRE(fixed.end == EndCriterion::ForceVanished);
    REQUIRE(fixed.withWall);
    // t_c is 550 steps: the fixed step's errors are of order h / t_c = 1.8e-3 (measured: time 3e-4,
    // restitution 4.9e-4, peak force 8.3e-4).
    CHECK(fixed.beginTime == Approx(exact.beginTime).epsilon(1e-9));
    CHECK(fixed.collisionalTime() == Approx(exact.collisionalTime()).epsilon(2e-3));
    CHECK(fixed.restitution() == Approx(exact.restitution()).epsilon(2e-3));
    CHECK(fixed.peakForce == Approx(exact.peakForce).epsilon(2e-3));
  }
  SECTION("fractional a = 0.3 (the fast memory through the law's own state), sphere against sphere") {
    testing::TwoBody setup;
    setup.timeStep = 1e-8;
    const auto law = std::make_shared<FractionalLaw>(1e5, 0.3, 0.3);
    const CollisionRecord exact = testing::firstCollision(*testing::makeTwoBody(setup, law), 1e-2);
    PackingWorld packing = packingOf(*testing::makeTwoBody(setup, law), law, setup.timeStep);
    const CollisionRecord fixed = testing::firstCollision(packing, 1e-2);
    REQUIRE(exact.end == fixed.end);
    CAPTURE(exact.collisionalTime(), fixed.collisionalTime(), exact.restitution(), fixed.restitution());
    // t_c is 3000 steps: h / t_c = 3.4e-4 bounds the errors (measured: time 1e-9, restitution 1.1e-6).
    CHECK(fixed.beginTime == Approx(exact.beginTime).epsilon(1e-9));
    CHECK(fixed.collisionalTime() == Approx(exact.collisionalTime()).epsilon(3.4e-4));
    CHECK(fixed.restitution() == Approx(exact.restitution()).epsilon(3.4e-4));
    CHECK(packing.fixedStepMemory() == nullptr);  // the step is below the kernel's delta (1e-7 s)
  }
  SECTION("fractional a = 0.3 on the engine's fixed-step memory, against the exact sums in the same engine") {
    testing::TwoBody setup;
    setup.timeStep = 2e-7;
    auto run = [&](FractionalMemoryChoice memory, bool fixedStep) {
      const auto law = std::make_shared<FractionalLaw>(1e5, 0.3, 0.3, FractionalScheme::L1, memory, 1e-2);
      PackingWorld packing = packingOf(*testing::makeTwoBody(setup, law), law, setup.timeStep);
      REQUIRE((packing.fixedStepMemory() != nullptr) == fixedStep);
      return testing::firstCollision(packing, 1e-2);
    };
    const CollisionRecord exact = run(FractionalMemoryChoice::Exact, false), fast = run(FractionalMemoryChoice::Fast, true);
    REQUIRE(exact.end == fast.end);
    INFO("relative differences: t_c " << fast.collisionalTime() / exact.collisionalTime() - 1 << ", e "
                                       << fast.restitution() / exact.restitution() - 1 << ", peak force "
                                       << fast.peakForce / exact.peakForce - 1);
    // The same steps; the forces differ by the kernels' errors (measured: t_c 1.3e-12, e 9.4e-14, peak 1.1e-12).
    CHECK(fast.beginTime == exact.beginTime);
    CHECK(fast.collisionalTime() == Approx(exact.collisionalTime()).epsilon(1e-9));
    CHECK(fast.restitution() == Approx(exact.restitution()).epsilon(1e-9));
    CHECK(fast.peakForce == Approx(exact.peakForce).epsilon(1e-9));
  }
}

TEST_CASE("packing: what it cannot run is refused, with what and where", "[packing]") {
  const Packing p = lattice(2);
  const auto law = std::make_shared<LinearLaw>(1e5, 0.4, false);
  MotionState overlapping = p.state;
  overlapping.position.col(1) = overlapping.position.col(0) + Vec3(2.9e-3, 0, 0);
  REQUIRE_THROWS_WITH(PackingWorld(p.spheres, p.walls, overlapping, Interactions{law, law}, PackingSettings{}),
                      Catch::Matchers::StartsWith("spheres 1 and 2 overlap by 0.0001 m at t = 0"));
  PackingSettings badStep;
  badStep.timeStep = 0;
  REQUIRE_THROWS_WITH(PackingWorld(p.spheres, p.walls, p.state, Interactions{law, law}, badStep),
                      "PackingWorld: the time step must be > 0");
  // Touching within the tolerance (1e-9 of the radius) is not an error: the pair starts from that
  // overlap, and a collision begins only past it (the re-contact rule).
  MotionState touching = p.state;
  touching.velocity.setZero();
  touching.position.col(1) = touching.position.col(0) + Vec3(3e-3 - 1e-13, 0, 0);
  PackingWorld resting(p.spheres, p.walls, touching, Interactions{law, law}, PackingSettings{});
  for (int s = 0; s < 10; ++s) resting.step();
  CHECK(resting.contactCount() == 0);
  touching.velocity.col(1) = Vec3(-0.01, 0, 0);
  PackingWorld approaching(p.spheres, p.walls, touching, Interactions{law, law}, PackingSettings{});
  approaching.step();
  REQUIRE(approaching.contactCount() == 1);
  approaching.finish();
  REQUIRE(approaching.log().size() == 1);
  CHECK(approaching.log()[0].end == EndCriterion::Unfinished);
  CHECK(approaching.log()[0].referenceOverlap == Approx(1e-13).epsilon(1e-3));
  CHECK(std::abs(approaching.log()[0].beginTime) < 1e-9 * 1e-6);  // it moves into the pair from the start
}

#if FRACVIZ_COUNTS_ALLOCATIONS  // not under AddressSanitizer (tests/AllocationCount.hpp)
TEST_CASE("packing: a step of the linear law, or of the fractional law on the fixed-step memory, allocates nothing",
          "[packing]") {
  // 512 spheres settling, contacts beginning and ending every step, on two threads; the collision
  // log off (it grows by design). After a warm-up (OpenMP's own set-up), 300 steps: no allocation.
  const Packing p = lattice(8);
  const auto fractional = std::make_shared<FractionalLaw>(1e5, 1.3, 0.3, FractionalScheme::L1,
                                                          FractionalMemoryChoice::Fast, 1e-3);
  for (const std::shared_ptr<const NormalLaw>& law : {std::shared_ptr<const NormalLaw>(), std::shared_ptr<const NormalLaw>(fractional)}) {
    PackingWorld world = settle(p, 2, 3e-4, law, false);
    INFO((law ? "fractional" : "linear") << " law");
    REQUIRE((world.fixedStepMemory() != nullptr) == (law != nullptr));
    for (int s = 0; s < 20; ++s) world.step();
    const std::size_t before = testing::allocationCount(), endedBefore = world.endedCount();
    for (int s = 0; s < 300; ++s) world.step();
    const std::size_t during = testing::allocationCount() - before;
    REQUIRE(world.endedCount() - endedBefore > 1000);  // collisions did begin and end meanwhile
    REQUIRE(world.neighbours().builds() == 1);
    CHECK(during == 0);
  }
}
#endif

namespace {

// A sphere (r = 1.5 mm, 2500 kg/m^3) touching a floor, sliding at v0 along x without spin, under
// gravity, friction mu = 0.3 without rolling resistance, on an overdamped linear law (the contact
// never lets go). It slides until v = 5/7 v0 = r w at t* = 2 v0 / (7 mu g), then rolls.
constexpr double slideRadius = 1.5e-3, slideSpeed = 0.1, slideMu = 0.3, slideStep = 1e-6;
struct Slide {
  std::vector<Sphere> spheres{Sphere::solid(1, slideRadius, 4.0 / 3.0 * pi * std::pow(slideRadius, 3) * 2500)};
  std::vector<Wall> walls{Wall{1, Vec3::Zero(), Vec3::UnitZ()}};
  MotionState state;
  Interactions laws;
  Slide() {
    state.position = Vec3(0, 0, slideRadius);
    state.velocity = Vec3(slideSpeed, 0, 0);
    state.omega.setZero(3, 1);
    const double m = spheres[0].mass;
    const auto law = std::make_shared<LinearLaw>(1e5, 1.1 * 2 * std::sqrt(1e5 * m), false);  // 1.1 x critical
    laws = Interactions{law, law};
    laws.wallFriction.staticCoefficient = laws.wallFriction.dynamicCoefficient = slideMu;
    laws.wallFriction.rollingLever = 0;
  }
};

PackingWorld frictionPacking(const Packing& p, int threads, double skin) {
  const Interactions laws = fracviz::testing::linearLaws(0.4, true);
  PackingSettings s;
  s.timeStep = 1e-6;
  s.gravity = Vec3(0, 0, -9.81);
  s.threads = threads;
  s.skin = skin;
  return PackingWorld(p.spheres, p.walls, p.state, laws, s);
}

}  // namespace

TEST_CASE("packing: a sphere sliding on a floor rolls at 5/7 of its speed when and as the event-located World says",
          "[packing][friction]") {
  const Slide slide;
  const double g = 9.81, rollsAt = 2 * slideSpeed / (7 * slideMu * g);  // 9.7 ms
  // The slip v - w r falls at (7/2) mu g; the contact rolls once it is inside eq47's ramp (eps2),
  // and its held force, still mu N, takes the rest of the slip away.
  const double entersRamp = rollsAt - slide.laws.wallFriction.eps2 / (3.5 * slideMu * g);
  PackingSettings s;
  s.timeStep = slideStep;
  s.gravity = Vec3(0, 0, -g);
  PackingWorld packing(slide.spheres, slide.walls, slide.state, slide.laws, s);
  WorldSettings ws;
  ws.timeStep = slideStep;
  ws.gravity = s.gravity;
  World world(slide.spheres, slide.walls, slide.state, slide.laws, ws);
  double rolled = -1;
  std::size_t sliding = 0;
  while (packing.time() < 1.5 * rollsAt) {
    packing.step();
    const std::vector<ContactView> c = packing.contacts();
    REQUIRE(c.size() == 1);  // the floor contact never ends
    if (c[0].friction == FrictionState::Sliding) ++sliding;
    if (rolled < 0 && c[0].friction == FrictionState::Rolling) rolled = packing.time();
    if (c[0].friction == FrictionState::Sliding) REQUIRE(c[0].tangentialForce.x() < 0);
  }
  world.advanceTo(packing.time());
  const double v = packing.state().velocity(0, 0), spin = packing.state().omega(1, 0);
  CAPTURE(rolled, entersRamp, rollsAt, v, spin * slideRadius, world.state().velocity(0, 0));
  // Measured: the switch within a step of the ramp's entry, v 8e-7 below 5/7 v0 (the slip fades
  // inside eq47's ramp, eps2 = 1e-4 m/s, before it rolls), and the same v and w as World to 1e-10.
  CHECK(std::abs(rolled - entersRamp) <= 2 * slideStep);
  CHECK(std::abs(static_cast<double>(sliding) * slideStep - entersRamp) <= 2 * slideStep);
  CHECK(v == Approx(5.0 / 7.0 * slideSpeed).epsilon(5e-6));
  CHECK(std::abs(v - spin * slideRadius) < 1e-6);  // rolling: the contact point is at rest
  CHECK(std::abs(packing.state().velocity(1, 0)) < 1e-15);
  CHECK(v == Approx(world.state().velocity(0, 0)).epsilon(1e-8));
  CHECK(spin == Approx(world.state().omega(1, 0)).epsilon(1e-8));
  CHECK(packing.contactTorque(0).y() == Approx(0).margin(1e-12));  // rolling freely: no torque left
}

TEST_CASE("packing: with friction, two threads, a rebuilt list and a restored checkpoint give the same bits",
          "[packing][friction]") {
  const Packing p = lattice(6);  // 216 spheres settling in a box, jittered: they slide, roll and stick
  PackingWorld one = frictionPacking(p, 1, 3e-4), two = frictionPacking(p, 2, 3e-4), rebuilt = frictionPacking(p, 2, 2e-8);
  std::vector<unsigned char> saved;
  for (int s = 0; s < 600; ++s) {
    one.step();
    two.step();
    rebuilt.step();
    if (s == 299) {
      StateWriter out;
      one.save(out);
      saved = out.bytes();
    }
  }
  std::size_t states[4] = {0, 0, 0, 0};
  for (const ContactView& c : one.contacts()) ++states[static_cast<int>(c.friction)];
  INFO("static " << states[1] << ", rolling " << states[2] << ", sliding " << states[3] << "; collisions ended "
                 << one.log().size() << ", list builds " << rebuilt.neighbours().builds());
  CHECK(states[0] == 0);
  CHECK(states[1] + states[2] > 50);
  CHECK(states[3] > 5);
  REQUIRE(rebuilt.neighbours().builds() > 50);
  REQUIRE(one.state().omega.norm() > 0);
  for (const PackingWorld* other : {&two, &rebuilt}) {
    REQUIRE(other->state().position == one.state().position);
    REQUIRE(other->state().velocity == one.state().velocity);
    REQUIRE(other->state().omega == one.state().omega);
    requireSameLog(other->log(), one.log());
  }
  PackingWorld restored = frictionPacking(p, 2, 3e-4);
  StateReader in(saved);
  restored.restore(in);
  in.expectEnd();
  while (restored.stepCount() < one.stepCount()) restored.step();
  REQUIRE(restored.state().position == one.state().position);
  REQUIRE(restored.state().omega == one.state().omega);
  requireSameLog(restored.log(), one.log());
  // Friction removes energy: the packing is slower than without it.
  PackingWorld frictionless = settle(p, 2, 3e-4);
  for (int s = 0; s < 600; ++s) frictionless.step();
  CHECK(one.kineticEnergy() < frictionless.kineticEnergy());
}
