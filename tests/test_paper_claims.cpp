// The words of the paper about Figs. 6-8, asserted on the numbers behind the figures (the scenes'
// trajectories, velocities and collision log), on scenes/five_particle.json (the paper's k = 1000)
// and scenes/five_particle_stiff.json (k = 1e6). docs/figures.md gives the measured values; the
// Fig. 5 claim is in tests/test_column.cpp.
#include "RunFracviz.hpp"
#include "TempDir.hpp"

#include "scene/SceneLoader.hpp"
#include "scene/SelectVariants.hpp"
#include "scene/WorldBuilder.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using fracviz::Vec3;

namespace {

struct Measured {
  double largestBend = 0;      // Fig. 6: the largest distance of a path from its chord, over the path's length
  double jumpShare = 0;        // Fig. 7: the share of particle 1's velocity change in its 8 busiest 0.25 ms windows
  int overlappingPairs = 0;    // Fig. 8: pairs of collisions whose [t_b, t_e] overlap
  std::size_t collisions = 0;
};

constexpr double window = 2.5e-4;  // s: longer than the stiff scene's collisions (0.1-0.2 ms)
constexpr std::size_t busiest = 8;  // particle 1's four collisions, each over at most two windows

Measured measure(const std::string& sceneFile, const std::string& variant) {
  const fracviz::RunSpec run =
      fracviz::selectVariants(fracviz::loadScene(fs::path(FRACVIZ_SOURCE_DIR) / "scenes" / sceneFile), {variant}).runs.front();
  const std::unique_ptr<fracviz::Simulation> sim = fracviz::buildSimulation(run, 1);
  const auto n = static_cast<std::size_t>(sim->state().position.cols());
  std::vector<std::vector<Vec3>> paths(n);
  std::vector<Vec3> windowStart;  // particle 1's velocity at each window's start
  auto sample = [&] {
    for (std::size_t i = 0; i < n; ++i) paths[i].push_back(sim->state().position.col(static_cast<Eigen::Index>(i)));
    if (sim->time() >= static_cast<double>(windowStart.size()) * window) windowStart.push_back(sim->state().velocity.col(0));
  };
  sample();
  while (sim->time() < run.duration) {
    sim->step();
    sample();
  }
  windowStart.push_back(sim->state().velocity.col(0));
  sim->finish();

  Measured m;
  for (const std::vector<Vec3>& path : paths) {
    double length = 0, farthest = 0;
    const Vec3 chord = path.back() - path.front();
    for (std::size_t k = 1; k < path.size(); ++k) length += (path[k] - path[k - 1]).norm();
    if (length < 0.01) continue;  // a particle that hardly moved has no path to bend
    for (const Vec3& x : path) {
      const Vec3 r = x - path.front();
      farthest = std::max(farthest, (r - r.dot(chord) / chord.squaredNorm() * chord).norm());
    }
    m.largestBend = std::max(m.largestBend, farthest / length);
  }
  std::vector<double> changes;
  for (std::size_t k = 1; k < windowStart.size(); ++k) changes.push_back((windowStart[k] - windowStart[k - 1]).norm());
  std::sort(changes.begin(), changes.end(), std::greater<>());
  const double total = std::accumulate(changes.begin(), changes.end(), 0.0);
  m.jumpShare = std::accumulate(changes.begin(), changes.begin() + std::min(busiest, changes.size()), 0.0) / total;
  const fracviz::CollisionLog& log = sim->log();
  m.collisions = log.size();
  for (std::size_t a = 0; a < log.size(); ++a)
    for (std::size_t b = a + 1; b < log.size(); ++b)
      if (log[a].beginTime < log[b].endTime && log[b].beginTime < log[a].endTime) ++m.overlappingPairs;
  return m;
}

}  // namespace

TEST_CASE("Fig. 6: at strong repulsion (a = 0.01) the particles fly apart on straight paths", "[paper][friction]") {
  // The paper: "linear" paths at a = 0.01, "different" at 0.97. Measured: 2.4 % at the paper's k,
  // 2.9 % at k = 1e6 (a path turns a little at each collision).
  for (const char* scene : {"five_particle.json", "five_particle_stiff.json"}) {
    const Measured strong = measure(scene, "a=0.01");
    CAPTURE(scene, strong.largestBend);
    CHECK(strong.largestBend < 0.04);
  }
}

TEST_CASE("Fig. 7 at k = 1e6: particle 1's velocity jumps at a = 0.01 and changes continuously at a = 0.97",
          "[paper][friction]") {
  // Measured: 1.00 and 0.43 (at the paper's k, a = 0.01: 0.34, no jumps).
  const Measured strong = measure("five_particle_stiff.json", "a=0.01"), weak = measure("five_particle_stiff.json", "a=0.97");
  CAPTURE(strong.jumpShare, weak.jumpShare);
  CHECK(strong.jumpShare > 0.95);
  CHECK(weak.jumpShare < 0.6);
}

TEST_CASE("Fig. 8 at k = 1e6: binary collisions at a = 0.01, overlapping ones at a = 0.97", "[paper][friction]") {
  const Measured strong = measure("five_particle_stiff.json", "a=0.01"), weak = measure("five_particle_stiff.json", "a=0.97");
  CAPTURE(strong.overlappingPairs, weak.overlappingPairs, strong.collisions, weak.collisions);  // measured: 0 and 8
  CHECK(strong.collisions == 5);
  CHECK(strong.overlappingPairs == 0);
  CHECK(weak.overlappingPairs >= 3);
}

TEST_CASE("Figs. 7-8 at the paper's k = 1000: the collisions at a = 0.01 overlap, so its binary collisions need a stiffer k",
          "[paper][friction]") {
  // What the stiff scene is for: with the paper's own k the a = 0.01 collisions last about 4 ms,
  // while particle 1 reaches spheres 3 and 2 within 0.3 ms.
  const Measured strong = measure("five_particle.json", "a=0.01");
  CAPTURE(strong.overlappingPairs, strong.jumpShare);  // measured: 8 overlapping pairs, jump share 0.34
  CHECK(strong.overlappingPairs > 0);
  CHECK(strong.jumpShare < 0.6);
}

namespace {

// The largest |(w_xi, w_eta)| of particle 1 in the frame of its contact with particle 5
// (local_frame.csv), per variant, from a run of `scene` with friction.spheres.rollingTorque set.
std::map<std::string, double> tangentialSpinIn15Frame(const std::string& scene, const std::string& rollingTorque) {
  TempDir tmp;
  auto json = nlohmann::json::parse(fracviz_test::slurp(fs::path(FRACVIZ_SOURCE_DIR) / "scenes" / scene));
  json["friction"]["spheres"]["rollingTorque"] = rollingTorque;
  const fs::path file = tmp.path() / "scene.json", output = tmp.path() / "out";
  std::ofstream(file) << json.dump();
  const fracviz_test::Outcome o = fracviz_test::fracviz({file.string(), "-q", "--no-figures", "-o", output.string()}, tmp.path());
  INFO("stderr: " << o.err);
  REQUIRE(o.exitCode == 0);
  std::map<std::string, double> largest;
  for (const char* variant : {"a=0.01", "a=0.97"}) {
    std::istringstream rows(fracviz_test::slurp(output / variant / "local_frame.csv"));
    std::string row;
    std::getline(rows, row);  // time,pair,w_xi,w_eta,w_zeta
    double most = 0;
    while (std::getline(rows, row)) {
      const std::vector<std::string> field = fracviz_test::csvFields(row);
      REQUIRE(field.size() == 5);
      most = std::max(most, std::hypot(std::stod(field[2]), std::stod(field[3])));
    }
    largest[variant] = most;
  }
  return largest;
}

}  // namespace

TEST_CASE("Fig. 7's local frame: eq3711 as printed gives the paper's smaller w_xi, w_eta at a = 0.01 (at k = 1e6), "
          "the opposing torque the reverse",
          "[paper][friction][cli]") {
  // The paper: particle 1's w_xi and w_eta in the 1-5 frame are smaller at a = 0.01 than at 0.97.
  // Measured at k = 1e6: 6.0 against 9.3 rad/s with eq3711 as printed, 12.1 against 4.2 with the
  // default torque opposing the rolling; at the paper's k = 1000 neither (31.8 against 6.6, 15.7
  // against 3.6). docs/physics.md says why the default stays.
  const auto printed = tangentialSpinIn15Frame("five_particle_stiff.json", "eq3711");
  const auto opposing = tangentialSpinIn15Frame("five_particle_stiff.json", "opposing");
  CAPTURE(printed.at("a=0.01"), printed.at("a=0.97"), opposing.at("a=0.01"), opposing.at("a=0.97"));
  CHECK(printed.at("a=0.01") < printed.at("a=0.97"));
  CHECK(opposing.at("a=0.01") > 2 * opposing.at("a=0.97"));
}
