// Every normal law of the registry (engine/laws/LawRegistry.hpp) through both engines: the
// event-located World and the fixed-step PackingWorld, on the calibration's head-on collision, plus
// Hertz-Tsuji against its closed forms.
#include "TwoBody.hpp"

#include "engine/laws/HertzLaw.hpp"
#include "engine/laws/fractional/FractionalLaw.hpp"
#include "engine/laws/LawRegistry.hpp"
#include "engine/laws/LinearLaw.hpp"
#include "engine/laws/WaltonBraunLaw.hpp"
#include "engine/packing/PackingWorld.hpp"
#include "engine/studies/Calibration.hpp"

#include <catch2/catch.hpp>

#include <gsl/gsl_sf_gamma.h>

#include <cmath>
#include <map>
#include <string>

using namespace fracviz;

namespace {

// Table 1's experiment: two spheres, m_eff = 7.06858e-6 kg, v0 = 0.5 m/s, t_c = 1e-4 s, e = 0.5.
const CalibrationTarget table1{};

// Table 1's target for the experiment's pair, or for one of its spheres against a wall (m_eff = m).
CalibrationTarget table1For(bool wall) {
  CalibrationTarget target = table1;
  target.withWall = wall;
  if (wall) target.effectiveMass = 2 * table1.effectiveMass;
  return target;
}

// The registered law of `type` calibrated to table1For(wall), once per test run: two test cases run
// every law, and each calibration is some twenty head-on collisions.
std::shared_ptr<const NormalLaw> table1Law(const std::string& type, bool wall) {
  static std::map<std::pair<std::string, bool>, std::shared_ptr<const NormalLaw>> calibrated;
  auto [it, fresh] = calibrated.try_emplace({type, wall});
  if (fresh) it->second = calibrateLaw(type, table1For(wall)).law;
  return it->second;
}

enum class Engine { World, Packing };

// The head-on experiment `setup` with `law` on `engine`, at setup.timeStep; collisionLog: the
// packing engine's (PackingSettings).
std::unique_ptr<Simulation> twoBodyOn(Engine engine, const testing::TwoBody& setup, std::shared_ptr<const NormalLaw> law,
                                      bool collisionLog = true) {
  std::unique_ptr<World> world = testing::makeTwoBody(setup, law);
  if (engine == Engine::World) return world;
  PackingSettings s;
  s.timeStep = setup.timeStep;
  s.collisionLog = collisionLog;
  return std::make_unique<PackingWorld>(world->spheres(), world->walls(), world->state(), Interactions{law, law}, s);
}

// The first collision of the head-on experiment, on `engine` at step `step`.
// The gap closes at t_b = 1.23e-8 s, inside the first step of either engine.
CollisionRecord collide(Engine engine, std::shared_ptr<const NormalLaw> law, double step, double speed = 0.5,
                        bool wall = false) {
  testing::TwoBody setup;
  setup.timeStep = step;
  setup.impactSpeed = speed;
  setup.withWall = wall;
  if (wall) setup.effectiveMass = 2 * setup.effectiveMass;
  setup.gap = 1.23e-8 * speed;
  return testing::firstCollision(*twoBodyOn(engine, setup, std::move(law)), 1e-2);
}

}  // namespace

TEST_CASE("every registered law runs through both engines and they agree on t_c and e", "[laws][packing]") {
  for (const LawSpec& spec : lawRegistry()) {
    if (!hasCalibration(spec.type)) continue;
    for (const bool wall : {false, true}) {
      DYNAMIC_SECTION(spec.type << (wall ? " against a wall" : " sphere against sphere")) {
        const CalibrationTarget target = table1For(wall);
        const auto law = table1Law(spec.type, wall);
        // The event engine at the calibration's own step reproduces the target to the calibration's
        // tolerance (its solvers stop at 1e-12, its begin differs: 8e-7 at most, measured) ...
        const CollisionRecord located = collide(Engine::World, law, target.collisionalTime / 200, 0.5, wall);
        CHECK(located.collisionalTime() == Approx(target.collisionalTime).epsilon(1e-5));
        CHECK(located.restitution() == Approx(target.restitution).epsilon(1e-5));
        // ... and the packing engine's velocity Verlet at t_c / 2000 gets there to its order in h / t_c.
        const CollisionRecord fixed = collide(Engine::Packing, law, target.collisionalTime / 2000, 0.5, wall);
        CAPTURE(located.collisionalTime(), fixed.collisionalTime(), located.restitution(), fixed.restitution());
        CHECK(fixed.end == located.end);
        CHECK(fixed.withWall == wall);
        CHECK(fixed.beginTime == Approx(located.beginTime).epsilon(1e-9));
        CHECK(fixed.collisionalTime() == Approx(located.collisionalTime()).epsilon(2e-3));
        CHECK(fixed.restitution() == Approx(located.restitution()).epsilon(2e-3));
        CHECK(fixed.peakForce == Approx(located.peakForce).epsilon(2e-3));
      }
    }
  }
}

TEST_CASE("the registry builds each law from its declared parameters, and declares their units", "[laws]") {
  for (const LawSpec& spec : lawRegistry()) {
    INFO(spec.type);
    CHECK(findLaw(spec.type) == &spec);
    CHECK(!spec.parameters.empty());
    for (const LawParameter& p : spec.parameters)
      if (p.kind == LawParameter::Kind::Number) CHECK(!p.unit.empty());
  }
  CHECK(findLaw("hooke") == nullptr);
  CHECK(lawTypeList() == "linear, kuwabara-kono, walton-braun, fractional, hertz");
  LawValues v;
  v.set("k", 2e5);
  v.set("c", 0.1);
  const auto law = findLaw("hertz")->make(v, LawContext{1.0});
  REQUIRE(law->name() == "hertz");
  const auto state = law->begin(NormalSample{0, 0, 0.5});
  // R = k zeta^(3/2) + c zeta^(1/4) zeta' at zeta = 1e-5 m, zeta' = 0.2 m/s.
  CHECK(state->force(NormalSample{0, 1e-5, 0.2}, StepSpan{}) ==
        Approx(2e5 * std::pow(1e-5, 1.5) + 0.1 * std::pow(1e-5, 0.25) * 0.2).epsilon(1e-14));
  CHECK(state->force(NormalSample{0, 0, 0.2}, StepSpan{}) == 0);
}

TEST_CASE("Hertz: without damping t_c follows its closed form, ~ v0^(-1/5); with Tsuji's damping e does not depend on v0",
          "[laws][packing]") {
  const double m = table1.effectiveMass, k = 2e5;
  // m zeta'' = -k zeta^(3/2): zeta_max = (5 m v0^2 / (4 k))^(2/5) and
  // t_c = 2 zeta_max / v0 * int_0^1 (1 - x^(5/2))^(-1/2) dx = 2 zeta_max / v0 * (2/5) B(2/5, 1/2).
  auto closedForm = [&](double v0) {
    const double peak = std::pow(5 * m * v0 * v0 / (4 * k), 0.4);
    return 2 * peak / v0 * 0.4 * gsl_sf_beta(0.4, 0.5);
  };
  const auto elastic = std::make_shared<HertzLaw>(k, 0.0);
  for (const Engine engine : {Engine::World, Engine::Packing}) {
    DYNAMIC_SECTION((engine == Engine::World ? "World" : "PackingWorld")) {
      const double step = engine == Engine::World ? 2e-7 : 2e-8;
      const CollisionRecord slow = collide(engine, elastic, step, 0.1), fast = collide(engine, elastic, step, 1.0);
      const double tolerance = engine == Engine::World ? 1e-6 : 1e-3;
      CHECK(slow.collisionalTime() == Approx(closedForm(0.1)).epsilon(tolerance));
      CHECK(fast.collisionalTime() == Approx(closedForm(1.0)).epsilon(tolerance));
      CHECK(fast.collisionalTime() / slow.collisionalTime() == Approx(std::pow(10.0, -0.2)).epsilon(tolerance));
      CHECK(slow.restitution() == Approx(1.0).epsilon(tolerance));

      const auto damped = std::make_shared<HertzLaw>(k, 0.3 * std::sqrt(m * k));
      const double e1 = collide(engine, damped, step, 0.1).restitution(), e2 = collide(engine, damped, step, 1.0).restitution();
      CAPTURE(e1, e2);
      CHECK(e1 < 0.9);
      CHECK(e1 == Approx(e2).epsilon(engine == Engine::World ? 1e-5 : 1e-3));
    }
  }
}

TEST_CASE("Hertz: calibration from (t_c, e) reproduces the target, for a pair and against a wall", "[laws][calibration]") {
  for (const bool wall : {false, true}) {
    CalibrationTarget t = table1;
    t.withWall = wall;
    t.restitution = 0.8;
    const CalibratedLaw law = calibrateHertz(t);
    CHECK(law.name == "hertz");
    CHECK(law.check.collisionalTime() == Approx(t.collisionalTime).epsilon(1e-5));
    CHECK(law.check.restitution() == Approx(t.restitution).epsilon(1e-5));
    // Tsuji's damping ratio c / sqrt(m k) sets e alone: the same e at another mass needs the same ratio.
    CalibrationTarget heavier = t;
    heavier.effectiveMass *= 4;
    const CalibratedLaw other = calibrateHertz(heavier);
    CHECK(other.coefficient("c") / std::sqrt(heavier.effectiveMass * other.coefficient("k")) ==
          Approx(law.coefficient("c") / std::sqrt(t.effectiveMass * law.coefficient("k"))).epsilon(1e-4));
  }
}

namespace {

// An oblique, spinning impact with friction: a sphere against a wall (the plane z = 0) or against
// a sphere at rest, offset so that the contact slides and may roll before it ends.
struct Oblique {
  std::vector<Sphere> spheres;
  std::vector<Wall> walls;
  MotionState state;
};
Oblique oblique(bool wall, double radius, double mass, double speed) {
  Oblique o;
  const int n = wall ? 1 : 2;
  for (int k = 0; k < n; ++k) o.spheres.push_back(Sphere::solid(k + 1, radius, mass));
  o.state.position.setZero(3, n);
  o.state.velocity.setZero(3, n);
  o.state.omega.setZero(3, n);
  const Vec3 direction = Vec3(0.6, 0.0, -0.8);  // 37 degrees from the normal
  if (wall) {
    o.walls.push_back(Wall{});
    o.state.position.col(0) = Vec3(0, 0, radius + 1e-9);
  } else {
    o.state.position.col(1) = Vec3(0, 0, -2 * radius - 1e-9);
  }
  o.state.velocity.col(0) = speed * direction;
  o.state.omega.col(0) = Vec3(0, 40.0, 0.0);  // topspin
  return o;
}

}  // namespace

TEST_CASE("friction: an oblique impact with topspin goes the same way through both engines, for every registered law",
          "[laws][packing][friction]") {
  const double radius = 3e-3, mass = 2 * table1.effectiveMass, speed = 0.5;
  FrictionParameters friction;
  friction.staticCoefficient = 0.4;
  friction.dynamicCoefficient = 0.3;
  for (const LawSpec& spec : lawRegistry()) {
    if (!hasCalibration(spec.type)) continue;
    for (const bool wall : {false, true}) {
      DYNAMIC_SECTION(spec.type << (wall ? " against a wall" : " sphere against sphere")) {
        const auto law = table1Law(spec.type, wall);
        const Oblique o = oblique(wall, radius, mass, speed);
        const Interactions laws{law, law, friction, friction};
        // The event engine's sliding contact needs a step this fine to stick when it should: at
        // t_c / 200 its slip stays at about 1e-3 m/s under the full mu N and it rolls four times
        // later (its friction does not yet converge in the step); the packing engine's answer at
        // t_c / 200 is already the converged one.
        WorldSettings ws;
        ws.timeStep = 2e-8;
        World world(o.spheres, o.walls, o.state, laws, ws);
        PackingSettings ps;
        ps.timeStep = 5e-7;
        PackingWorld packing(o.spheres, o.walls, o.state, laws, ps);
        const CollisionRecord located = testing::firstCollision(world, 1e-2);
        const CollisionRecord fixed = testing::firstCollision(packing, 1e-2);
        // Both a little past the end, at the same time: the bodies' motion after the collision.
        const double after = std::max(world.time(), packing.time()) + 1e-5;
        world.advanceTo(after);
        packing.advanceTo(after);
        CAPTURE(located.collisionalTime(), fixed.collisionalTime(), located.restitution(), fixed.restitution(),
                toString(located.outcome), toString(fixed.outcome));
        REQUIRE(located.end != EndCriterion::Unfinished);
        CHECK(fixed.end == located.end);
        CHECK(fixed.outcome == located.outcome);
        CHECK(fixed.collisionalTime() == Approx(located.collisionalTime()).epsilon(3e-3));
        CHECK(fixed.restitution() == Approx(located.restitution()).epsilon(3e-3));
        // Friction turned the spheres (the second one from rest): their spins and velocities changed,
        // the same in both engines.
        const Eigen::Matrix3Xd dwWorld = world.state().omega - o.state.omega, dwPacking = packing.state().omega - o.state.omega;
        const Eigen::Matrix3Xd dvWorld = world.state().velocity - o.state.velocity,
                               dvPacking = packing.state().velocity - o.state.velocity;
        CAPTURE(world.state().omega, packing.state().omega, world.state().velocity, packing.state().velocity);
        // Measured: spins to 5.6e-3 (the fractional law against a wall; 3e-5 or less for pairs),
        // velocities to 8.1e-4, t_c to 2e-3 (velocity Verlet's error at h = t_c / 200).
        CHECK(dwWorld.norm() > 0.1 * o.state.omega.norm());
        CHECK((dwPacking - dwWorld).norm() < 1e-2 * dwWorld.norm());
        CHECK((dvPacking - dvWorld).norm() < 2e-3 * dvWorld.norm());
      }
    }
  }
}

TEST_CASE("a = 1: Def. 3 ends the collision once, with the pair stopped, on both engines and against a wall",
          "[laws][packing][fractional]") {
  // R = c zeta' fades as the approach does, exponentially: at R = 1e-6 of its peak the pair still
  // closes in at 1e-6 of its impact speed. Without the stick it went on without a force and began a
  // second collision at the same instant, unfinished at the end of the run.
  const bool wall = GENERATE(false, true);
  const Engine engine = GENERATE(Engine::World, Engine::Packing);
  // The packing engine without a collision log too: the physics may not depend on the log.
  const bool logged = engine == Engine::World ? true : GENERATE(true, false);
  CAPTURE(wall, engine == Engine::World ? "World" : "PackingWorld", logged);
  testing::TwoBody setup;
  setup.timeStep = 2e-6;
  setup.withWall = wall;
  setup.gap = 1e-8;
  const auto law = std::make_shared<FractionalLaw>(5000, 0.1, 1.0);
  const std::unique_ptr<Simulation> sim = twoBodyOn(engine, setup, law, logged);
  const auto* packing = dynamic_cast<const PackingWorld*>(sim.get());
  while (sim->time() < 3e-3) sim->step();
  const Vec3 v = sim->state().velocity.col(0) - (wall ? Vec3::Zero() : Vec3(sim->state().velocity.col(1)));
  const double approach = wall ? v.dot(-sim->walls().front().normal) : v.dot(sim->pairGeometry(0, 1).normal);
  CHECK(std::abs(approach) < 1e-15);  // stopped, and it stays stopped
  CHECK(sim->contacts().empty());  // no second collision going on
  if (packing) CHECK(packing->endedCount() == 1);
  sim->finish();
  if (!logged) {
    CHECK(sim->log().empty());
    return;
  }
  REQUIRE(sim->log().size() == 1);
  const CollisionRecord& r = sim->log().front();
  CHECK(r.end == EndCriterion::ForceDecayed);
  CHECK(r.collisionalTime() == Approx(1e-3).epsilon(0.05));  // about 14 m_eff / c: R falls as exp(-c t / m_eff)
  CHECK(r.normalVelocityEnd == 0);
  CHECK(r.restitution() == 0);
  CHECK(!std::signbit(r.restitution()));
}

TEST_CASE("Walton-Braun: a re-contact reloads on k2 from the pair's plastic state, on both engines",
          "[laws][packing]") {
  // A sphere let down slowly on a wall under gravity: the first collision indents it plastically and
  // ends by eq25; gravity brings it back before it leaves the wall, and each re-contact reloads on k2
  // from the residual overlap (docs/physics.md, re-contact rule).
  const double k1 = 3924, k2 = 15697;
  const auto law = std::make_shared<WaltonBraunLaw>(k1, k2);
  const std::vector<Sphere> spheres{Sphere::solid(1, 3e-3, 1.41e-5)};
  MotionState start;
  start.position = Vec3(0, 0, 3e-3 + 1e-8);
  start.velocity = Vec3(0, 0, -2.5e-3);
  start.omega.setZero(3, 1);
  const Vec3 gravity(0, 0, -9.81);
  WorldSettings ws;
  ws.timeStep = 2e-6;
  ws.gravity = gravity;
  World world(spheres, {Wall{}}, start, Interactions{law, law}, ws);
  PackingSettings ps;
  ps.timeStep = 2e-7;  // its ends are found at a step: a finer one, to compare with World's located ones
  ps.gravity = gravity;
  PackingWorld packing(spheres, {Wall{}}, start, Interactions{law, law}, ps);
  for (Simulation* sim : {static_cast<Simulation*>(&world), static_cast<Simulation*>(&packing)}) {
    while (sim->time() < 1.5e-3) sim->step();
    sim->finish();
  }
  for (const Simulation* sim : {static_cast<const Simulation*>(&world), static_cast<const Simulation*>(&packing)}) {
    const CollisionLog& log = sim->log();
    CAPTURE(sim == &world ? "World" : "PackingWorld", log.size());
    REQUIRE(log.size() >= 3);
    CHECK(log[0].end == EndCriterion::ForceVanished);
    CHECK(log[0].peakForce == Approx(k1 * log[0].peakOverlap).epsilon(1e-9));  // loading on k1
    for (std::size_t k = 1; k + 1 < log.size(); ++k) {
      CAPTURE(k);
      CHECK(log[k].referenceOverlap == Approx(log[k - 1].residualOverlap).epsilon(1e-3));
      CHECK(log[k].peakOverlap < log[0].peakOverlap);
      // On k2 (on k1 it would be a quarter of that). The packing engine's peaks are taken at its
      // steps, the force and the overlap of one step apart: 3e-4.
      CHECK(log[k].peakForce == Approx(k2 * (log[k].peakOverlap - log[k].referenceOverlap)).epsilon(1e-3));
    }
  }
  // The same collisions on both engines.
  CHECK(packing.log()[0].residualOverlap == Approx(world.log()[0].residualOverlap).epsilon(5e-3));
  CHECK(packing.log()[1].peakForce == Approx(world.log()[1].peakForce).epsilon(1e-3));
  CHECK(packing.log()[1].beginTime == Approx(world.log()[1].beginTime).epsilon(1e-3));
}

TEST_CASE("an overlap past a radius is reported once, when it happens, and marked in the record, on both engines",
          "[laws][packing]") {
  // Equal spheres of radius 3 mm at 0.5 m/s on a linear spring soft enough to reach
  // v0 sqrt(m_eff / k) = 5.9 mm: past the radius, so the contact plane lies beyond both centres.
  const bool wall = GENERATE(false, true);
  const Engine engine = GENERATE(Engine::World, Engine::Packing);
  CAPTURE(wall, engine == Engine::World ? "World" : "PackingWorld");
  testing::TwoBody setup;
  setup.timeStep = 1e-5;
  setup.withWall = wall;
  if (wall) setup.effectiveMass = 2 * setup.effectiveMass;
  const double k = wall ? 0.1 : 0.05, peak = setup.impactSpeed * std::sqrt(setup.effectiveMass / k);
  const auto law = std::make_shared<LinearLaw>(k, 0.0, false);
  const std::unique_ptr<Simulation> sim = twoBodyOn(engine, setup, law);
  std::vector<OverlapBeyondRadius> found;
  double passedAt = -1;  // the first step at which the overlap is past the radius
  while (sim->time() < 0.08) {
    sim->step();
    const auto now = sim->takeOverlapsBeyondRadius();
    found.insert(found.end(), now.begin(), now.end());
    const double overlap =
        wall ? setup.radius - sim->walls().front().distance(sim->state().position.col(0)) : sim->pairGeometry(0, 1).overlap;
    if (passedAt < 0 && overlap > setup.radius) passedAt = sim->time();
  }
  sim->finish();
  REQUIRE(found.size() == 1);
  CHECK(found[0].first == 1);
  CHECK(found[0].second == (wall ? sim->walls().front().id : 2));
  CHECK(found[0].withWall == wall);
  CHECK(found[0].radius == setup.radius);
  CHECK(found[0].overlap > setup.radius);
  CHECK(found[0].time == passedAt);
  REQUIRE(sim->log().size() == 1);
  CHECK(sim->log().front().beyondRadius);
  CHECK(sim->log().front().peakOverlap == Approx(peak).epsilon(1e-3));
  // A collision that stays inside the radius is not marked.
  const CollisionRecord stiff = collide(engine, std::make_shared<LinearLaw>(5000, 0.0, false), 2e-6, 0.5, wall);
  CHECK_FALSE(stiff.beyondRadius);
}
