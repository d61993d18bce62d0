// Restarts of the packing engine: a checkpoint taken at any step, with contacts going on and
// friction on, continues bit for bit. A saved packing holds the contact slots in progress by their
// index in the neighbour list, a table most of whose entries are apart and not saved: read back as
// lengths (bounded by the bytes left), most restarts were refused.
#include "safety/Safety.hpp"

#include "engine/core/StateArchive.hpp"
#include "scene/SceneLoader.hpp"
#include "scene/WorldBuilder.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>

using namespace safety;

namespace {

// 18 spheres (3 x 3 x 2, 20 um apart) closing in on the middle column and falling on a floor, in a
// box of 5 walls 20 um off the outer spheres: sphere-sphere and sphere-wall contacts begin after
// about 50 steps and end within 400, with friction. The skin (50 um) keeps every wall in the
// neighbour list of the outer spheres from the start, so the list has far more wall entries than a
// saved state before the first wall contact has bytes left.
std::string packingScene(double duration = 8e-4) {
  const double r = 0.003, gap = 2e-5, d = 2 * r + gap, floorGap = 1e-5, side = d + r + gap;
  std::string particles;
  int id = 0;
  for (int layer = 0; layer < 2; ++layer)
    for (int ix = -1; ix <= 1; ++ix)
      for (int iy = -1; iy <= 1; ++iy) {
        char text[256];
        std::snprintf(text, sizeof text,
                      R"(%s{"id": %d, "radius": %.17g, "mass": 1.413716e-05, "position": [%.17g, %.17g, %.17g], )"
                      R"("velocity": [%.17g, %.17g, -0.1]})",
                      id == 0 ? "" : ",\n    ", id + 1, r, ix * d, iy * d, r + floorGap + layer * d, -0.2 * ix,
                      -0.2 * iy);
        particles += text;
        ++id;
      }
  char walls[512];
  std::snprintf(walls, sizeof walls,
                R"({"id": 1, "point": [0, 0, 0], "normal": [0, 0, 1]}, {"id": 2, "point": [%.17g, 0, 0], "normal": [1, 0, 0]},
    {"id": 3, "point": [%.17g, 0, 0], "normal": [-1, 0, 0]}, {"id": 4, "point": [0, %.17g, 0], "normal": [0, 1, 0]},
    {"id": 5, "point": [0, %.17g, 0], "normal": [0, -1, 0]})",
                -side, side, -side, side);
  return R"({"name": "packing_restart", "time": {"step": 2e-06, "duration": )" + std::to_string(duration) + R"(},
  "engine": {"type": "packing", "skin": 5e-05},
  "gravity": [0, 0, -9.81],
  "laws": {"spheres": {"type": "fractional", "k": 5000, "c": 0.1, "a": 0.3}},
  "friction": {"spheres": {"staticCoefficient": 0.5, "dynamicCoefficient": 0.4}},
  "particles": [
    )" + particles + R"(],
  "walls": [)" + walls + R"(],
  "output": {"every": 10}})";
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }  // NaN too: unfinished collisions

bool sameBits(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b) {
  return a.cols() == b.cols() && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

}  // namespace

TEST_CASE("packing engine: a checkpoint at every step, contacts and friction going on, restores and continues bit "
          "for bit, at 1 and 2 threads",
          "[safety][restart][packing]") {
  const fracviz::SceneSpec scene = fracviz::parseSceneText(packingScene(), "packing_restart.json");
  REQUIRE(scene.runs.size() == 1);
  const fracviz::RunSpec& run = scene.runs[0];
  for (const int threads : {1, 2}) {
    DYNAMIC_SECTION(threads << (threads == 1 ? " thread" : " threads")) {
      auto world = fracviz::buildSimulation(run, threads);
      auto restored = fracviz::buildSimulation(run, threads);  // restored from every step's checkpoint in turn
      std::size_t withContacts = 0, withWallContacts = 0, withFriction = 0, restoredSteps = 0;
      std::vector<unsigned char> middle;  // the checkpoint at step 150, continued to the end below
      while (world->stepCount() < 400) {  // the scene's duration
        fracviz::StateWriter out;
        world->save(out);
        if (world->stepCount() == 150) middle = out.bytes();
        const std::vector<fracviz::ContactView> contacts = world->contacts();
        withContacts += !contacts.empty();
        withWallContacts += std::any_of(contacts.begin(), contacts.end(), [](const auto& c) { return c.record.withWall; });
        withFriction += std::any_of(contacts.begin(), contacts.end(),
                                    [](const auto& c) { return c.friction != fracviz::FrictionState::None; });
        fracviz::StateReader in(out.bytes());
        INFO("step " << world->stepCount() << ", t = " << world->time() << ", " << contacts.size() << " contacts");
        REQUIRE_NOTHROW(restored->restore(in));
        REQUIRE_NOTHROW(in.expectEnd());
        world->step();
        restored->step();
        REQUIRE(restored->stepCount() == world->stepCount());
        REQUIRE(sameBits(restored->state().position, world->state().position));
        REQUIRE(sameBits(restored->state().velocity, world->state().velocity));
        REQUIRE(sameBits(restored->state().omega, world->state().omega));
        REQUIRE(restored->contacts().size() == world->contacts().size());
        ++restoredSteps;
      }
      CHECK(restoredSteps == 400);
      CHECK(withContacts > 100);  // measured: contacts from step 50 on
      CHECK(withWallContacts > 50);
      CHECK(withFriction > 50);
      REQUIRE(!middle.empty());
      auto continued = fracviz::buildSimulation(run, threads);
      fracviz::StateReader in(middle);
      continued->restore(in);
      while (continued->stepCount() < world->stepCount()) continued->step();
      continued->finish();
      world->finish();
      CHECK(sameBits(continued->state().position, world->state().position));
      CHECK(sameBits(continued->state().omega, world->state().omega));
      REQUIRE(continued->log().size() == world->log().size());
      CHECK(world->log().size() > 10);
      for (std::size_t k = 0; k < world->log().size(); ++k) {
        CHECK(continued->log()[k].id == world->log()[k].id);
        CHECK(sameBits(continued->log()[k].endTime, world->log()[k].endTime));
        CHECK(sameBits(continued->log()[k].peakForce, world->log()[k].peakForce));
      }
    }
  }
}

TEST_CASE("packing engine: fracviz --until T then --restart, for T before, during and after the contacts, writes "
          "what the uninterrupted run writes",
          "[safety][restart][packing]") {
  // OpenMP's threads wait without spinning: on a loaded machine two spinning threads make each run
  // seconds long. The results do not depend on it.
  setenv("OMP_WAIT_POLICY", "passive", 1);
  TempDir tmp;
  writeFile(tmp.path() / "scene.json", packingScene());
  const Outcome whole = safety::fracviz({"scene.json", "-q", "-o", "whole", "--threads", "1"}, tmp.path());
  INFO("uninterrupted: " << whole.err);
  REQUIRE(whole.exitCode == 0);
  const fs::path reference = tmp.path() / "whole";
  int point = 0;
  for (const char* until : {"5e-05", "0.00012", "0.0002", "0.0003", "0.0006"}) {
    const std::string dir = "until" + std::to_string(point++);
    // The first half at one thread, the rest at two: the results do not depend on it.
    const Outcome first = safety::fracviz({"scene.json", "-q", "-o", dir, "--until", until, "--threads", "1"}, tmp.path());
    INFO("--until " << until << ": " << first.err);
    REQUIRE(first.exitCode == 0);
    REQUIRE(fs::exists(tmp.path() / dir / "checkpoint.h5"));
    const Outcome second = safety::fracviz({"--restart", dir + "/checkpoint.h5", "-q", "--threads", "2"}, tmp.path());
    INFO("--restart: " << second.err);
    REQUIRE(second.exitCode == 0);
    CHECK_FALSE(fs::exists(tmp.path() / dir / "checkpoint.h5"));
    CHECK(partialFiles(tmp.path() / dir).empty());
    for (const char* file : {"base/timeseries.csv", "base/collisions.csv", "summary.json"}) {
      INFO(file);
      CHECK(slurp(tmp.path() / dir / file) == slurp(reference / file));
    }
  }
  CHECK(slurp(reference / "base" / "collisions.csv").size() > 200);  // the collisions are there to compare
}
