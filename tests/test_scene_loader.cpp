// parseScene on inline JSON: defaults, derived quantities, variants and the exact error messages.
#include "engine/laws/fractional/FractionalLaw.hpp"
#include "engine/laws/LinearLaw.hpp"
#include "scene/JsonReader.hpp"
#include "scene/SceneLoader.hpp"
#include "scene/SelectVariants.hpp"

#include <catch2/catch.hpp>

#include <numbers>

using fracviz::parseScene;
using fracviz::SceneError;
using nlohmann::json;

namespace {

// The smallest complete scene: two spheres, one law, nothing optional.
json minimalScene() {
  return json::parse(R"({
    "name": "unit",
    "time": { "step": 2e-6, "duration": 1e-4 },
    "laws": { "spheres": { "type": "fractional", "k": 5000, "c": 0.1, "a": 0.3 } },
    "particles": [
      { "radius": 0.003, "mass": 1.413716e-5, "position": [0, 0, 0], "velocity": [0.25, 0, 0] },
      { "radius": 0.003, "mass": 1.413716e-5, "position": [0.00600615, 0, 0] }
    ]
  })");
}

std::string errorOf(const json& scene) {
  try {
    parseScene(scene, "inline");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("an output block, even empty, keeps a frame every step and the event frames", "[scene]") {
  json scene = minimalScene();
  scene["output"] = json::object();
  const fracviz::RunSpec run = parseScene(scene, "inline").runs.at(0);
  CHECK(run.every == 1);
  CHECK(run.everyTime == 0);
  CHECK(run.eventFrames);
}

TEST_CASE("defaults are applied to a minimal scene", "[scene]") {
  const fracviz::SceneSpec scene = parseScene(minimalScene(), "inline");
  CHECK(scene.name == "unit");
  CHECK(scene.description.empty());
  REQUIRE(scene.runs.size() == 1);
  const fracviz::RunSpec& run = scene.runs[0];
  CHECK(run.name == "base");
  REQUIRE(run.spheres.size() == 2);
  CHECK(run.spheres[0].id == 1);  // id = index + 1
  CHECK(run.spheres[1].id == 2);
  CHECK(run.initial.t == 0);
  CHECK(run.initial.omega.isZero(0));
  CHECK(run.initial.velocity.col(1).isZero(0));
  CHECK(run.initial.velocity(0, 0) == 0.25);
  CHECK(run.settings.gravity.isZero(0));
  CHECK(run.settings.timeStep == 2e-6);
  CHECK(run.settings.locateTolerance == 1e-9);
  CHECK(run.settings.decayThreshold == 1e-6);
  CHECK(run.settings.touchTolerance == 1e-9);
  CHECK(run.duration == 1e-4);
  // No output block: 200 frames at uniform time, no event frames.
  CHECK(run.every == 1);
  CHECK(run.everyTime == Approx(1e-4 / 200).epsilon(1e-15));
  CHECK_FALSE(run.eventFrames);
  CHECK(run.vtk);
  CHECK(run.hdf5);
  CHECK(run.flushEvery == 100);
  CHECK(run.trace.empty());
  CHECK(run.walls.empty());
  REQUIRE(run.laws.spheres != nullptr);
  CHECK(run.laws.walls == run.laws.spheres);  // laws.walls defaults to laws.spheres
  const auto* law = dynamic_cast<const fracviz::FractionalLaw*>(run.laws.spheres.get());
  REQUIRE(law != nullptr);
  CHECK(law->conversionDegree() == 0.3);
  CHECK(law->horizon() == 1e-4);  // no collision outlives the run: the fast memory's kernel stops there
  CHECK(law->kernelFor(0.3)->horizon() == 1e-4);
  CHECK(run.resolved == minimalScene());
}

TEST_CASE("mass from density and the inertia of a solid sphere", "[scene]") {
  json s = minimalScene();
  s["particles"][1].erase("mass");
  s["particles"][1]["density"] = 125;
  const fracviz::RunSpec run = parseScene(s, "inline").runs.at(0);
  const double r = 0.003;
  const double mass = 4.0 / 3.0 * std::numbers::pi * r * r * r * 125;
  CHECK(mass == Approx(1.4137166941e-5).epsilon(1e-9));
  CHECK(run.spheres[1].mass == Approx(mass).epsilon(1e-14));
  CHECK(run.spheres[1].inertia == Approx(0.4 * mass * r * r).epsilon(1e-14));
  CHECK(run.spheres[1].inertia == Approx(5.08938010e-11).epsilon(1e-8));
  CHECK(run.spheres[0].mass == 1.413716e-5);  // a given mass is taken as is
  CHECK(run.spheres[0].inertia == Approx(0.4 * 1.413716e-5 * r * r).epsilon(1e-14));
}

TEST_CASE("walls, ids, trace and a separate wall law", "[scene]") {
  json s = minimalScene();
  s["particles"][0]["id"] = 7;
  s["walls"] = json::parse(R"([{ "point": [0, 0, -0.01], "normal": [0, 0, 2] }])");
  s["laws"]["walls"] = json::parse(R"({ "type": "linear", "k": 5225, "c": 0.0981, "allowTension": true })");
  s["output"] = json::parse(R"({ "every": 5, "trace": [[2, 7]] })");
  const fracviz::RunSpec run = parseScene(s, "inline").runs.at(0);
  CHECK(run.spheres[0].id == 7);
  CHECK(run.spheres[1].id == 2);
  REQUIRE(run.walls.size() == 1);
  CHECK(run.walls[0].id == 1);
  CHECK(run.walls[0].normal.isApprox(fracviz::Vec3::UnitZ()));  // normalised
  CHECK(run.walls[0].point.z() == -0.01);
  REQUIRE(dynamic_cast<const fracviz::LinearLaw*>(run.laws.walls.get()) != nullptr);
  CHECK(run.laws.walls->allowsTension());
  CHECK(run.laws.walls != run.laws.spheres);
  CHECK(run.every == 5);
  REQUIRE(run.trace.size() == 1);
  CHECK(run.trace[0] == std::pair<int, int>(2, 7));
}

TEST_CASE("output cadence and switches: everyTime, events, vtk, hdf5, flushEvery", "[scene]") {
  json s = minimalScene();
  s["output"] = json::parse(R"({ "everyTime": 2.5e-5, "events": false, "vtk": false, "hdf5": true, "flushEvery": 7 })");
  const fracviz::RunSpec run = parseScene(s, "inline").runs.at(0);
  CHECK(run.everyTime == 2.5e-5);
  CHECK(run.every == 1);
  CHECK_FALSE(run.eventFrames);
  CHECK_FALSE(run.vtk);
  CHECK(run.hdf5);
  CHECK(run.flushEvery == 7);
  s["output"]["every"] = 3;
  CHECK(errorOf(s) == "inline: output: give either every or everyTime, not both");
  s["output"].erase("everyTime");
  s["output"]["flushEvery"] = 2.5;
  CHECK(errorOf(s) == "inline: output.flushEvery: expected an integer, got 2.5");
}

TEST_CASE("a variant's merge patch changes exactly the patched value", "[scene][variants]") {
  json s = minimalScene();
  s["variants"] = json::parse(R"([
    { "name": "a=0.3", "description": "as the base" },
    { "name": "a=0.5", "description": "softer", "set": { "laws": { "spheres": { "a": 0.5 } } } },
    { "name": "linear", "set": { "laws": { "spheres": { "type": "linear", "k": 7316, "c": 0.0979, "a": null } } } }
  ])");
  const fracviz::SceneSpec scene = parseScene(s, "inline");
  REQUIRE(scene.runs.size() == 3);
  CHECK(scene.runs[0].name == "a=0.3");
  CHECK(scene.runs[0].description == "as the base");
  CHECK(scene.runs[0].resolved == minimalScene());

  json expected = minimalScene();
  expected["laws"]["spheres"]["a"] = 0.5;
  CHECK(scene.runs[1].resolved == expected);
  CHECK(scene.runs[1].description == "softer");
  const auto* law = dynamic_cast<const fracviz::FractionalLaw*>(scene.runs[1].laws.spheres.get());
  REQUIRE(law != nullptr);
  CHECK(law->conversionDegree() == 0.5);
  CHECK(scene.runs[1].settings.timeStep == scene.runs[0].settings.timeStep);
  CHECK(scene.runs[1].initial.position == scene.runs[0].initial.position);

  CHECK(dynamic_cast<const fracviz::LinearLaw*>(scene.runs[2].laws.spheres.get()) != nullptr);
  CHECK_FALSE(scene.runs[2].resolved["laws"]["spheres"].contains("a"));  // null removes the key
}

TEST_CASE("a sweep makes one variant per value, named and described by it, the values patched at their path",
          "[scene][variants]") {
  json s = minimalScene();
  s["variants"] = json::parse(R"([
    { "name": "fig2", "description": "Fig. 2", "set": { "laws": { "spheres": { "k": 4000 } } },
      "sweep": { "laws.spheres.a": { "values": [-0.2, 0, 1.3] } } },
    { "name": "grid", "sweep": { "laws.spheres.a": { "from": 0.1, "to": 0.3, "count": 3 },
                                 "time.step": { "values": [1e-6, 2e-6] } } },
    { "name": "other" }
  ])");
  const fracviz::SceneSpec scene = parseScene(s, "inline");
  REQUIRE(scene.runs.size() == 3 + 6 + 1);
  CHECK(scene.runs[0].name == "fig2_a=-0.2");
  CHECK(scene.runs[0].description == "Fig. 2, a = -0.2");
  CHECK(scene.runs[2].name == "fig2_a=1.3");
  json expected = minimalScene();
  expected["laws"]["spheres"]["k"] = 4000;  // the variant's set, then the swept value
  expected["laws"]["spheres"]["a"] = 1.3;
  CHECK(scene.runs[2].resolved == expected);
  // Several keys: every combination, the first key slowest; from-to-count ends at `to` exactly.
  CHECK(scene.runs[3].name == "grid_a=0.1_step=1e-06");
  CHECK(scene.runs[4].name == "grid_a=0.1_step=2e-06");
  CHECK(scene.runs[5].name == "grid_a=0.2_step=1e-06");
  CHECK(scene.runs[4].description == "a = 0.1, step = 2e-06");
  CHECK(scene.runs[8].resolved["laws"]["spheres"]["a"].get<double>() == 0.3);
  CHECK(scene.runs[8].settings.timeStep == 2e-6);
  CHECK(scene.runs[9].name == "other");
}

TEST_CASE("a sweep's mistakes name its path", "[scene][variants][errors]") {
  auto sweepError = [](const char* sweep) {
    json s = minimalScene();
    s["variants"] = json::array({json{{"name", "v"}, {"sweep", json::parse(sweep)}}});
    return errorOf(s);
  };
  CHECK(sweepError(R"({})") == "inline: variants[0].sweep: expected at least one \"path.to.key\": {\"values\": [...]} or "
                               "{\"from\", \"to\", \"count\"}, got {}");
  CHECK(sweepError(R"({"laws.spheres.a": {"values": []}})") ==
        "inline: variants[0].sweep[\"laws.spheres.a\"].values: expected a non-empty array, got []");
  CHECK(sweepError(R"({"laws.spheres.a": {"from": 0, "to": 1, "count": 1}})") ==
        "inline: variants[0].sweep[\"laws.spheres.a\"].count: must be an integer from 2 to 10000, got 1");
  CHECK(sweepError(R"({"laws.spheres.a": {"values": [0.1], "count": 2}})") ==
        "inline: variants[0].sweep[\"laws.spheres.a\"]: give either values or from, to and count, not both (count)");
  CHECK(sweepError(R"({"name": {"values": ["x"]}})") ==
        "inline: variants[0].sweep.name: cannot sweep name (it describes the scene, not a run)");
  CHECK(sweepError(R"({"laws.spheres.a": {"values": [0.1, 0.1]}})") ==
        "inline: variants[0].sweep: two of its values give the variant name v_a=0.1");
  // A value the scene does not take: the generated variant is named, as any variant is.
  CHECK(sweepError(R"({"laws.spheres.a": {"values": [0.1, 2.5]}})") ==
        "inline: variants[0] (v_a=2.5): laws.spheres.a: must be in (-2, 2), got 2.5");
  CHECK(sweepError(R"({"laws.spheres.a": {"from": 0, "to": 1, "count": 200}, "time.step": {"from": 1e-6, "to": 2e-6, "count": 200}})") ==
        "inline: variants[0].sweep: gives more than 10000 variants");
}

TEST_CASE("selecting variants by name", "[scene][variants]") {
  json s = minimalScene();
  s["variants"] = json::parse(R"([{ "name": "x" }, { "name": "y" }, { "name": "z" }])");
  const fracviz::SceneSpec scene = parseScene(s, "inline");
  const fracviz::SceneSpec picked = fracviz::selectVariants(scene, {"z", "x", "z"});
  REQUIRE(picked.runs.size() == 2);
  CHECK(picked.runs[0].name == "x");  // the scene's order, repeats ignored
  CHECK(picked.runs[1].name == "z");
  CHECK(fracviz::selectVariants(scene, {}).runs.size() == 3);
  CHECK_THROWS_WITH(fracviz::selectVariants(scene, {"w"}), "unknown variant \"w\" (scene unit has: x, y, z)");
}

TEST_CASE("error messages name the JSON path, the expectation and the value found", "[scene][errors]") {
  SECTION("out of range") {
    json s = minimalScene();
    s["particles"][1]["radius"] = -0.003;
    CHECK(errorOf(s) == "inline: particles[1].radius: must be > 0, got -0.003");
  }
  SECTION("wrong type") {
    json s = minimalScene();
    s["time"]["step"] = "fast";
    CHECK(errorOf(s) == "inline: time.step: expected a number, got \"fast\"");
  }
  SECTION("not a 3-vector") {
    json s = minimalScene();
    s["particles"][0]["position"] = json::array({1, 2});
    CHECK(errorOf(s) == "inline: particles[0].position: expected an array of 3 numbers, got [1,2]");
  }
  SECTION("missing keys") {
    json s = minimalScene();
    s["time"].erase("step");
    CHECK(errorOf(s) == "inline: time.step: required key is missing");
    s = minimalScene();
    s.erase("particles");
    CHECK(errorOf(s) == "inline: particles: required key is missing");
  }
  SECTION("mass xor density") {
    json s = minimalScene();
    s["particles"][0]["density"] = 125;
    CHECK(errorOf(s) == "inline: particles[0]: give either mass or density, not both");
    s["particles"][0].erase("density");
    s["particles"][0].erase("mass");
    CHECK(errorOf(s) == "inline: particles[0].mass: required key is missing (or give density)");
  }
  SECTION("unknown law type") {
    json s = minimalScene();
    s["laws"]["spheres"]["type"] = "hooke";
    CHECK(errorOf(s) ==
          "inline: laws.spheres.type: must be one of linear, kuwabara-kono, walton-braun, fractional, hertz, got \"hooke\"");
  }
  SECTION("law coefficient ranges") {
    json s = minimalScene();
    s["laws"]["spheres"]["a"] = -2;
    CHECK(errorOf(s) == "inline: laws.spheres.a: must be in (-2, 2), got -2");
    s["laws"]["spheres"] = json::parse(R"({ "type": "walton-braun", "k1": 3924, "k2": 3923.5 })");
    CHECK(errorOf(s) == "inline: laws.spheres.k2: must be >= k1 (3924), got 3923.5");
    s["laws"]["spheres"] = json::parse(R"({ "type": "linear", "k": 7316, "c": -1 })");
    CHECK(errorOf(s) == "inline: laws.spheres.c: must be >= 0, got -1");
    s["laws"]["spheres"] = json::parse(R"({ "type": "hertz", "k": 2e5, "c": 0.01 })");
    CHECK(errorOf(s) == "(no error)");
    s["laws"]["spheres"].erase("c");
    CHECK(errorOf(s) == "inline: laws.spheres.c: required key is missing");
    s["laws"]["spheres"] = json::parse(R"({ "type": "hertz", "k": 2e5, "c": 0.01, "a": 0.5 })");
    CHECK(errorOf(s).starts_with("inline: laws.spheres.a: unknown key"));
    s["laws"]["spheres"] = json::parse(R"({ "type": "fractional", "k": 5225, "c": 0.297, "a": -1.5, "memory": "fast" })");
    CHECK(errorOf(s) == "inline: laws.spheres.memory: must be exact for a = -1.5 (the fast memory needs a in (-1, 2)), "
                        "got \"fast\"");
  }
  SECTION("overlap at t = 0 names the later particle") {
    json s = minimalScene();
    s["particles"][1]["position"] = json::array({0.005, 0, 0});
    CHECK(errorOf(s) == "inline: particles[1].position: overlaps particle 1 by 0.001 m at t = 0");
  }
  SECTION("touching within the tolerance is allowed") {
    json s = minimalScene();
    s["particles"][1]["position"] = json::array({0.006 - 1e-12, 0, 0});
    CHECK(errorOf(s) == "(no error)");
  }
  SECTION("duplicate ids, also through the default") {
    json s = minimalScene();
    s["particles"][1]["id"] = 1;
    CHECK(errorOf(s) == "inline: particles[1].id: must be unique (particles[0] has the same id), got 1");
    s["particles"][1].erase("id");
    s["particles"][0]["id"] = 2;
    CHECK(errorOf(s) == "inline: particles[1]: id defaults to 2 (index + 1), which particles[0] already uses; "
                        "give an explicit unique id");
  }
  SECTION("trace pairs") {
    json s = minimalScene();
    s["output"]["trace"] = json::parse("[[1, 2], [2, 3]]");
    CHECK(errorOf(s) == "inline: output.trace[1][1]: must be the id of a particle, got 3");
    s["output"]["trace"] = json::parse("[[2, 2]]");
    CHECK(errorOf(s) == "inline: output.trace[0]: must name two different particles, got [2,2]");
  }
  SECTION("an error inside a variant is prefixed with the variant") {
    json s = minimalScene();
    s["variants"] = json::parse(R"([{ "name": "ok" }, { "name": "a=2.5", "set": { "laws": { "spheres": { "a": 2.5 } } } }])");
    CHECK(errorOf(s) == "inline: variants[1] (a=2.5): laws.spheres.a: must be in (-2, 2), got 2.5");
  }
  SECTION("no source name, no prefix") {
    json s = minimalScene();
    s["time"]["duration"] = 1e-6;
    CHECK_THROWS_WITH(parseScene(s, ""), "time.duration: must be >= time.step (2e-06), got 1e-06");
  }
}

TEST_CASE("unknown keys are rejected with the list of expected keys", "[scene][errors]") {
  json s = minimalScene();
  s["particles"][0]["colour"] = "red";
  CHECK(errorOf(s) == "inline: particles[0].colour: unknown key (expected one of: id, radius, mass, density, "
                      "position, velocity, omega)");
  s = minimalScene();
  s["time"]["steps"] = 10;
  CHECK(errorOf(s) == "inline: time.steps: unknown key (expected one of: step, duration)");
  s = minimalScene();
  s["Name"] = "x";
  CHECK(errorOf(s) == "inline: Name: unknown key (expected one of: name, description, variants, time, gravity, "
                      "collision, engine, laws, friction, particles, walls, output)");
  // switching the law type in a variant without nulling the old law's keys
  s = minimalScene();
  s["variants"] = json::parse(R"([{ "name": "lin", "set": { "laws": { "spheres": { "type": "linear", "k": 1, "c": 0 } } } }])");
  CHECK(errorOf(s) == "inline: variants[0] (lin): laws.spheres.a: unknown key (expected one of: type, k, c, allowTension)");
}
