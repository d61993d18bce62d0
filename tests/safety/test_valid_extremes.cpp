// Valid numbers at the edge of the scale never crash fracviz: a time step of 1e-18 s, a speed of
// 1e6 m/s, and a calibration target of 1e-300 s each end with an exit code and a message, where the
// time-step trial once read the first collision of an empty log.
#include "safety/Safety.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

using namespace safety;

namespace {

nlohmann::json pairWith(double step, double duration, double speed) {
  nlohmann::json scene = nlohmann::json::parse(pairScene("extreme"));
  scene["time"] = {{"step", step}, {"duration", duration}};
  scene["particles"][0]["velocity"] = {speed, 0, 0};
  scene["output"] = {{"every", 100}, {"vtk", false}};
  return scene;
}

// The summary of a run of `scene` that must end with exit 0.
nlohmann::json runToSummary(const nlohmann::json& scene, const TempDir& tmp) {
  writeFile(tmp.path() / "scene.json", scene.dump());
  const Outcome o = fracviz({(tmp.path() / "scene.json").string(), "-q", "-o", (tmp.path() / "out").string()}, tmp.path());
  INFO("stderr: " << o.err);
  REQUIRE(o.exitCode == 0);
  return nlohmann::json::parse(slurp(tmp.path() / "out" / "summary.json"));
}

}  // namespace

TEST_CASE("a time step of 1e-18 s runs its steps", "[safety][input]") {
  TempDir tmp;
  const nlohmann::json summary = runToSummary(pairWith(1e-18, 1e-15, 0.25), tmp);
  CHECK(summary["complete"] == true);
  CHECK(summary["variants"][0]["steps"] == 1000);
}

TEST_CASE("a speed of 1e6 m/s runs to its end", "[safety][input]") {
  TempDir tmp;
  const nlohmann::json summary = runToSummary(pairWith(1e-6, 1e-4, 1e6), tmp);
  CHECK(summary["complete"] == true);
  CHECK(summary["variants"][0]["steps"] == 100);
}

TEST_CASE("calibrate with a collisional time of 1e-300 s says no coefficient reaches it", "[safety][input]") {
  TempDir tmp;
  const Outcome o = fracviz({"calibrate", "--time", "1e-300"}, tmp.path());
  CHECK(o.exitCode == 2);
  CHECK(o.err == "fracviz: calibrate: the collision did not end within 100 t_c: no coefficient of this law reaches the target\n");
}
