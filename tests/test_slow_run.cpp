// The warning for a run the event engine will take long over (app/SlowRunCheck.hpp): the
// projection from a pace, the threshold, the message with both engines' estimates, and the packing
// engine timed on a real scene.
#include "app/SlowRunCheck.hpp"
#include "scene/SceneLoader.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

using fracviz::RunPace;

TEST_CASE("a run projected past a minute on the event engine is warned about, with the packing engine's estimate",
          "[cli][slow]") {
  // 2 s of wall time for the first 1e-5 s of 2e-3 s: 398 s more.
  const RunPace pace{2.0, 0.0, 1e-5, 2e-3};
  CHECK(fracviz::projectedSeconds(pace) == Approx(398.0).epsilon(1e-12));
  // A restart from t = 1e-3 s: the same 1e-5 s in 2 s leaves 0.99e-3 s, 198 s.
  CHECK(fracviz::projectedSeconds({2.0, 1e-3, 1.01e-3, 2e-3}) == Approx(198.0).epsilon(1e-9));
  CHECK(std::isinf(fracviz::projectedSeconds({2.0, 0.5, 0.5, 1.0})));  // no progress yet

  const auto warning = fracviz::slowRunWarning("dense", pace, 60.0, 0.25, "");
  REQUIRE(warning);
  CHECK(*warning ==
        "variant dense: the event engine will take about 6.6 min more at the pace of its first 2 s (t = 1e-05 of "
        "0.002 s); every collision begin and end splits the step for every sphere, so its cost grows with their "
        "number. The packing engine (\"engine\": {\"type\": \"packing\"}: fixed steps, each collision located from "
        "its pair's own motion) would take about 0.25 s (docs/scenes.md, \"The packing engine\")");
  const auto refused = fracviz::slowRunWarning("five", pace, 60.0, std::nullopt, "it has no localFrame output");
  REQUIRE(refused);
  CHECK_THAT(*refused, Catch::EndsWith("The packing engine cannot run this scene: it has no localFrame output"));
  // Under the limit: nothing.
  CHECK_FALSE(fracviz::slowRunWarning("quick", {2.0, 0.0, 1e-3, 2e-3}, 60.0, 0.1, ""));

  CHECK(fracviz::durationText(12.5) == "12 s");
  CHECK(fracviz::durationText(398) == "6.6 min");
  CHECK(fracviz::durationText(3 * 3600) == "3 h");
  CHECK(fracviz::durationText(5 * 86400) == "5 days");
}

TEST_CASE("the packing engine's estimate is timed on the scene itself", "[cli][slow]") {
  const auto scene = fracviz::loadScene((std::filesystem::path(FRACVIZ_SOURCE_DIR) / "scenes" / "box3d.json").string());
  REQUIRE(scene.runs.size() == 1);
  std::string refusal;
  const auto whole = fracviz::packingEstimate(scene.runs[0], 0.0, 0.05, 1, refusal);
  REQUIRE(whole);
  CHECK(refusal.empty());
  CHECK(*whole > 0);  // a time measured here: only that there is one (no timing is asserted)
  CHECK(std::isfinite(*whole));
  // At the end there is nothing left to take.
  const auto none = fracviz::packingEstimate(scene.runs[0], scene.runs[0].duration, 0.05, 1, refusal);
  REQUIRE(none);
  CHECK(*none == 0);
  // A scene asking for what the packing engine does not write: no estimate, the reason instead.
  fracviz::RunSpec local = scene.runs[0];
  local.localFrames = {{1, 2}};
  CHECK_FALSE(fracviz::packingEstimate(local, 0.0, 0.05, 1, refusal));
  CHECK(refusal == "its output.localFrame is not written by the packing engine");
}
