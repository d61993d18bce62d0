// Friction that converges in the time step: the five-particle scene of Figs. 6-8 (scenes/five_particle.json,
// coupled torsion-sliding, rolling and static friction in five overlapping collisions) at dt = 1e-6,
// 5e-7 and 2.5e-7 s on both engines. docs/physics.md ("Friction that converges") has the numbers.
#include "scene/SceneLoader.hpp"
#include "scene/SelectVariants.hpp"
#include "scene/WorldBuilder.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Collision {
  int first = 0, second = 0;
  double begin = 0, duration = 0;
};

// The scene's collisions in the order they began.
std::vector<Collision> collisionsOf(const std::string& variant, fracviz::EngineKind engine, double timeStep) {
  fracviz::RunSpec run = fracviz::selectVariants(
      fracviz::loadScene(fs::path(FRACVIZ_SOURCE_DIR) / "scenes" / "five_particle.json"), {variant}).runs.front();
  run.engine = engine;
  run.settings.timeStep = timeStep;
  const std::unique_ptr<fracviz::Simulation> sim = fracviz::buildSimulation(run, 1);
  while (sim->time() < run.duration) sim->step();
  sim->finish();
  std::vector<Collision> out;
  for (const fracviz::CollisionRecord& r : sim->log()) {
    REQUIRE(r.end != fracviz::EndCriterion::Unfinished);
    out.push_back(Collision{r.first, r.second, r.beginTime, r.collisionalTime()});
  }
  std::sort(out.begin(), out.end(), [](const Collision& a, const Collision& b) { return a.begin < b.begin; });
  return out;
}

std::string sequence(const std::vector<Collision>& c) {
  std::ostringstream s;
  for (const Collision& x : c) s << x.first << "-" << x.second << " ";
  return s.str();
}

// The largest relative difference of the collisions' durations, pair by pair in the same order.
double largestDurationDifference(const std::vector<Collision>& a, const std::vector<Collision>& b) {
  double largest = 0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k)
    largest = std::max(largest, std::abs(a[k].duration - b[k].duration) / b[k].duration);
  return largest;
}

}  // namespace

TEST_CASE("friction converges in the time step: the five-particle scene gives the same collisions at dt = 1e-6, "
          "5e-7 and 2.5e-7 s on both engines",
          "[friction][convergence]") {
  const std::string variant = GENERATE(std::string("a=0.01"), std::string("a=0.97"));
  const fracviz::EngineKind engine = GENERATE(fracviz::EngineKind::Event, fracviz::EngineKind::Packing);
  const std::vector<Collision> coarse = collisionsOf(variant, engine, 1e-6), middle = collisionsOf(variant, engine, 5e-7),
                               fine = collisionsOf(variant, engine, 2.5e-7);
  const double coarseToMiddle = largestDurationDifference(coarse, middle),
               middleToFine = largestDurationDifference(middle, fine);
  CAPTURE(variant, engine == fracviz::EngineKind::Event ? "event" : "packing", sequence(fine), coarseToMiddle,
          middleToFine);
  REQUIRE(fine.size() == 5);  // 1-3, 1-2, 3-5, 1-5, 1-4 (Fig. 8)
  CHECK(sequence(coarse) == sequence(fine));
  CHECK(sequence(middle) == sequence(fine));
  // Before the rolling resistance acted in every friction state it moved with the stick-slip
  // switching: 3-5 at a = 0.97 lasted 1.68 ms at 5e-7 and 2.14 ms at 2.5e-7 (27 %). Now the
  // differences are some 1e-5 to 1e-4.
  CHECK(middleToFine < 1e-3);
  CHECK(coarseToMiddle < 1e-3);
}

TEST_CASE("friction converges to the same collisions on both engines: the five-particle scene at dt = 2.5e-7 s",
          "[friction][convergence]") {
  const std::string variant = GENERATE(std::string("a=0.01"), std::string("a=0.97"));
  const std::vector<Collision> event = collisionsOf(variant, fracviz::EngineKind::Event, 2.5e-7),
                               packing = collisionsOf(variant, fracviz::EngineKind::Packing, 2.5e-7);
  const double difference = largestDurationDifference(event, packing);
  CAPTURE(variant, sequence(event), difference);
  REQUIRE(sequence(event) == sequence(packing));
  CHECK(difference < 2e-4);  // measured: 8e-5 at a = 0.01, 3e-5 at a = 0.97
}
