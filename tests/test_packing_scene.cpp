// The packing engine reached from a scene ("engine": {"type": "packing"}) through the fracviz
// binary: it agrees with the event engine on a head-on collision, its files hold its state, and
// they do not depend on --threads. (Its checkpoints: the restart tests, tests/CMakeLists.txt.)
#include "RunFracviz.hpp"
#include "TempDir.hpp"
#include "VtkReadBack.hpp"

#include "results/PvdCollection.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <vtkCellData.h>
#include <vtkPointData.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using fracviz::Vec3;
using fracviz_test::arrayOf;
using fracviz_test::Outcome;
using fracviz_test::readPolyData;
using fracviz_test::slurp;
using fracviz_test::tupleOf;
using Json = nlohmann::json;

namespace {

Json sphere(int id, double radius, double mass, Vec3 x, Vec3 v) {
  return {{"id", id}, {"radius", radius}, {"mass", mass}, {"position", {x.x(), x.y(), x.z()}}, {"velocity", {v.x(), v.y(), v.z()}}};
}

// Two spheres of 3 mm radius head-on at 0.25 m/s each, 6.15 um apart, on the linear law: t_c is
// about 1.0e-4 s, 340 steps of 3e-7 s. Every step is a frame.
constexpr double radius = 0.003, mass = 1.413716e-05, speed = 0.25, gap = 6.15e-6, timeStep = 3e-7;
Json headOn(const std::string& engine) {
  Json s = {{"name", "head_on"},
            {"time", {{"step", timeStep}, {"duration", 1.5e-4}}},
            {"engine", {{"type", engine}}},
            {"laws", {{"spheres", {{"type", "linear"}, {"k", 5000}, {"c", 0.1}}}}},
            {"particles", Json::array()},
            {"output", {{"every", 1}, {"events", false}, {"trace", {{1, 2}}}}}};
  s["particles"].push_back(sphere(1, radius, mass, Vec3(0, 0, 0), Vec3(speed, 0, 0)));
  s["particles"].push_back(sphere(2, radius, mass, Vec3(2 * radius + gap, 0, 0), Vec3(-speed, 0, 0)));
  return s;
}

// tests/scenes/packing_box.json: 27 spheres in a box on the fractional law, with many collisions
// across the threads' blocks (its description says how).
Json lattice() { return Json::parse(slurp(fs::path(FRACVIZ_SOURCE_DIR) / "tests" / "scenes" / "packing_box.json")); }

fs::path writeScene(const fs::path& dir, const Json& scene, const std::string& name) {
  const fs::path file = dir / name;
  std::ofstream(file) << scene.dump(2);
  return file;
}

Outcome run(const fs::path& scene, const fs::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{scene.string(), "-q", "--no-figures", "-o", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return fracviz_test::fracviz(args, out.parent_path());
}

struct SeriesRow {
  double time, overlap, velocity, force;
  bool inCollision;
};

std::vector<SeriesRow> series(const fs::path& file) {  // timeseries.csv, one traced pair
  std::istringstream in(slurp(file));
  std::string line;
  std::getline(in, line);
  REQUIRE(line == "time,pair,overlap,normal_velocity,normal_force,in_collision");
  std::vector<SeriesRow> rows;
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    SeriesRow r{};
    std::string pair;
    int flag = 0;
    fields >> r.time >> pair >> r.overlap >> r.velocity >> r.force >> flag;
    REQUIRE(pair == "1-2");
    r.inCollision = flag == 1;
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

TEST_CASE("packing engine from a scene: a head-on collision as the event engine gives it, and its files hold it",
          "[packing][cli][output]") {
  TempDir tmp;
  const fs::path packingOut = tmp.path() / "packing", eventOut = tmp.path() / "event";
  const Outcome p = run(writeScene(tmp.path(), headOn("packing"), "packing.json"), packingOut, {"--threads", "2"});
  INFO(p.err);
  REQUIRE(p.exitCode == 0);
  const Outcome e = run(writeScene(tmp.path(), headOn("event"), "event.json"), eventOut);
  INFO(e.err);
  REQUIRE(e.exitCode == 0);

  const Json ps = Json::parse(slurp(packingOut / "summary.json"))["variants"][0];
  const Json es = Json::parse(slurp(eventOut / "summary.json"))["variants"][0];
  CHECK(ps["steps"] == 500);
  CHECK(ps["events"] == 0);  // no step is split
  CHECK(es["events"] == 2);  // World splits the steps at t_b and t_e
  REQUIRE(ps["collisions"].size() == 1);
  REQUIRE(es["collisions"].size() == 1);
  const Json& pc = ps["collisions"][0];
  const Json& ec = es["collisions"][0];
  CHECK(pc["pair"] == "1-2");
  CHECK(pc["end_criterion"] == ec["end_criterion"]);
  // t_b: the gap closes at gap / (2 v), inside a step; both engines locate it to round-off.
  const double tb = gap / (2 * speed);
  CHECK(std::abs(pc["t_begin"].get<double>() - tb) < 1e-15);
  CHECK(std::abs(ec["t_begin"].get<double>() - tb) < 1e-15);
  // Velocity Verlet samples the damping at the half step: first order in h (test_packing shows the
  // error halving with h). Here, damping ratio 0.27 at 340 steps: e 2.8e-3 and t_c 1.2e-3 apart.
  const double tc = ec["collisional_time"].get<double>(), restitution = ec["restitution"].get<double>();
  CHECK(tc > 1e-4);
  CHECK(std::abs(pc["collisional_time"].get<double>() - tc) < 2e-3 * tc);
  CHECK(std::abs(pc["restitution"].get<double>() - restitution) < 4e-3 * restitution);
  CHECK(std::abs(pc["peak_force"].get<double>() - ec["peak_force"].get<double>()) < 2e-3 * ec["peak_force"].get<double>());

  // timeseries.csv: a row per step; the largest force is the log's peak, sampled at the same steps.
  const std::vector<SeriesRow> rows = series(packingOut / "base" / "timeseries.csv");
  REQUIRE(rows.size() == 501);
  double largest = 0;
  std::size_t during = 0, middle = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    CHECK(std::abs(rows[k].time - static_cast<double>(k) * timeStep) < 1e-18);
    largest = std::max(largest, rows[k].force);
    if (rows[k].inCollision) {
      ++during;
      if (rows[k].force > rows[middle].force) middle = k;
    }
  }
  CHECK(largest == pc["peak_force"].get<double>());
  CHECK(std::abs(static_cast<double>(during) - pc["collisional_time"].get<double>() / timeStep) <= 1.0);

  // The VTK frames at the peak: one contact, collision id 0 (the packing engine numbers at the end),
  // the force -R n on sphere 1 (n = +x), and sphere 1's total force is that force.
  const fs::path frames = packingOut / "base" / "frames";
  const auto contacts = readPolyData(frames / fracviz::frameFileName("contacts", middle));
  REQUIRE(contacts->GetNumberOfLines() == 1);
  vtkCellData* cd = contacts->GetCellData();
  CHECK(arrayOf(cd, "collision_id")->GetTuple1(0) == 0);
  CHECK(arrayOf(cd, "overlap")->GetTuple1(0) == Approx(rows[middle].overlap).epsilon(1e-14));
  const Vec3 normalForce = tupleOf(arrayOf(cd, "normal_force"), 0);
  CHECK((normalForce - Vec3(-rows[middle].force, 0, 0)).norm() < 1e-14 * rows[middle].force);
  CHECK(tupleOf(arrayOf(cd, "tangential_force"), 0).norm() == 0);
  const auto particles = readPolyData(frames / fracviz::frameFileName("particles", middle));
  const Vec3 onFirst = tupleOf(arrayOf(particles->GetPointData(), "force"), 0);
  CHECK((onFirst - normalForce).norm() < 1e-12 * normalForce.norm());
  CHECK(arrayOf(particles->GetPointData(), "active_contacts")->GetTuple1(1) == 1);
  CHECK(fs::exists(packingOut / "base" / "run.h5"));
  CHECK(fs::exists(packingOut / "base" / "collisions.csv"));
}

TEST_CASE("packing engine from a scene: the files are the same on 1 and 2 threads", "[packing][cli][output]") {
  TempDir tmp;
  const fs::path scene = writeScene(tmp.path(), lattice(), "lattice.json");
  const fs::path one = tmp.path() / "one", two = tmp.path() / "two";
  const Outcome a = run(scene, one, {"--threads", "1"});
  INFO(a.err);
  REQUIRE(a.exitCode == 0);
  const Outcome b = run(scene, two, {"--threads", "2"});
  INFO(b.err);
  REQUIRE(b.exitCode == 0);

  const Json summary = Json::parse(slurp(one / "summary.json"))["variants"][0];
  std::size_t pairs = 0, walls = 0;
  for (const Json& c : summary["collisions"]) (c["pair"].get<std::string>().find("-w") != std::string::npos ? walls : pairs) += 1;
  INFO("sphere-sphere collisions " << pairs << ", sphere-wall " << walls);
  CHECK(pairs >= 10);
  CHECK(walls >= 9);  // the bottom layer lands
  for (const char* file : {"summary.json", "base/collisions.csv", "base/timeseries.csv"}) {
    INFO(file);
    CHECK(slurp(one / file) == slurp(two / file));
  }
  std::size_t compared = 0;
  for (const auto& entry : fs::directory_iterator(one / "base" / "frames")) {
    INFO(entry.path().filename());
    CHECK(slurp(entry.path()) == slurp(two / "base" / "frames" / entry.path().filename()));
    ++compared;
  }
  CHECK(compared == 2 * (6000 / 100 + 1) + 3);  // particles and contacts per frame, walls.vtp, two .pvd

  // output.summaryCollisions false: summary.json counts the same collisions instead of listing them.
  Json counted = lattice();
  counted["output"]["summaryCollisions"] = false;
  const fs::path three = tmp.path() / "counted";
  const Outcome c = run(writeScene(tmp.path(), counted, "counted.json"), three, {"--threads", "2"});
  INFO(c.err);
  REQUIRE(c.exitCode == 0);
  const Json short_ = Json::parse(slurp(three / "summary.json"))["variants"][0];
  CHECK_FALSE(short_.contains("collisions"));
  CHECK(short_["collision_count"] == summary["collisions"].size());
  Json ends = Json::object(), outcomes = Json::object();
  for (const Json& e : summary["collisions"]) {
    ends[e["end_criterion"].get<std::string>()] = ends.value(e["end_criterion"].get<std::string>(), 0) + 1;
    outcomes[e["outcome"].get<std::string>()] = outcomes.value(e["outcome"].get<std::string>(), 0) + 1;
  }
  CHECK(short_["end_criteria"] == ends);
  CHECK(short_["outcomes"] == outcomes);
  CHECK(slurp(three / "base" / "collisions.csv") == slurp(one / "base" / "collisions.csv"));
}

TEST_CASE("packing engine from a scene: with friction, the contacts' tangential forces and states are in the frames",
          "[packing][cli][output]") {
  TempDir tmp;
  Json scene = lattice();
  scene["friction"] = {{"spheres", {{"staticCoefficient", 0.5}, {"dynamicCoefficient", 0.4}}}};
  // Spin about z in the bottom and top layers (particle ids 1, 4, 7, ... are the bottom one): their
  // contacts start sliding, the middle layer's (no spin, no tangential motion) roll.
  for (Json& p : scene["particles"]) {
    const int layer = (p["id"].get<int>() - 1) % 3;
    p["omega"] = {0, 0, 100.0 * (layer - 1)};
  }
  scene["output"]["every"] = 25;  // a frame every 50 us
  const fs::path file = writeScene(tmp.path(), scene, "friction.json");
  const fs::path one = tmp.path() / "one", two = tmp.path() / "two";
  const Outcome a = run(file, one, {"--threads", "1"});
  INFO(a.err);
  REQUIRE(a.exitCode == 0);
  const Outcome b = run(file, two, {"--threads", "2"});
  REQUIRE(b.exitCode == 0);
  CHECK(slurp(one / "base" / "collisions.csv") == slurp(two / "base" / "collisions.csv"));
  // The spheres meet at 2.5 ms (frame 50) and part by 2.65 ms.
  std::size_t sliding = 0, held = 0;
  for (std::size_t frame = 50; frame <= 53; ++frame) {
    const auto c = readPolyData(one / "base" / "frames" / fracviz::frameFileName("contacts", frame));
    vtkCellData* cd = c->GetCellData();
    for (vtkIdType q = 0; q < c->GetNumberOfLines(); ++q) {
      const int state = static_cast<int>(arrayOf(cd, "friction_state")->GetTuple1(q));
      const Vec3 tangential = tupleOf(arrayOf(cd, "tangential_force"), q), normal = tupleOf(arrayOf(cd, "normal_force"), q);
      CHECK(state >= 1);
      CHECK(std::abs(tangential.dot(normal)) <= 1e-12 * tangential.norm() * normal.norm());
      CHECK(tangential.norm() <= 0.5 * normal.norm() * (1 + 1e-12));  // |T| <= mu_s N
      if (state == 3) ++sliding;
      if (state == 1 || state == 2) ++held;
    }
  }
  INFO("sliding " << sliding << ", rolling or static " << held);
  CHECK(sliding > 0);
  CHECK(held > 0);
}

TEST_CASE("packing engine from a scene: a bad --threads is refused by name", "[packing][cli][bad-input]") {
  TempDir tmp;
  const fs::path scene = writeScene(tmp.path(), headOn("packing"), "packing.json");
  for (const char* bad : {"0", "1025", "-2"}) {
    const Outcome threads = run(scene, tmp.path() / "threads", {"--threads", bad});
    CHECK(threads.exitCode == 2);
    CHECK(threads.err == std::string("fracviz: --threads: must be an integer from 1 to 1024, got ") + bad + "\n");
    CHECK_FALSE(fs::exists(tmp.path() / "threads"));
  }
}
