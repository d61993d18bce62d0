// The fracviz command line as a user runs it: exit codes, messages, and what it writes (or not).
#include "RunFracviz.hpp"
#include "TempDir.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using fracviz_test::fracviz;
using fracviz_test::Outcome;
using fracviz_test::quoted;
using fracviz_test::slurp;

namespace {

const fs::path sourceDir = FRACVIZ_SOURCE_DIR;
const fs::path badScenes = sourceDir / "tests" / "bad_scenes";
const fs::path goodScene = sourceDir / "scenes" / "two_particle.json";

struct Expectation {
  std::string file, message;
};

std::vector<Expectation> expectations() {
  std::ifstream in(badScenes / "expected.txt");
  std::vector<Expectation> list;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    if (tab == std::string::npos) throw std::runtime_error("expected.txt: no tab in: " + line);
    list.push_back({line.substr(0, tab), line.substr(tab + 1)});
  }
  return list;
}

bool anyPartialFile(const fs::path& dir) {
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.path().extension() == ".partial") return true;
  return false;
}

}  // namespace

TEST_CASE("every bad scene is rejected with exit code 2, its message, and no output", "[cli][bad-input]") {
  const std::vector<Expectation> list = expectations();
  REQUIRE(list.size() >= 14);
  for (const Expectation& e : list) {
    DYNAMIC_SECTION(e.file) {
      if (e.file != "does_not_exist.json") REQUIRE(fs::exists(badScenes / e.file));
      TempDir tmp;
      const fs::path output = tmp.path() / "out";
      const Outcome o = fracviz({(badScenes / e.file).string(), "-o", output.string(), "--quiet"}, tmp.path());
      INFO("stderr: " << o.err);
      CHECK(o.exitCode == 2);
      CHECK(o.err.rfind("fracviz: ", 0) == 0);
      CHECK(o.err.find(e.message) != std::string::npos);
      CHECK(o.out.empty());
      CHECK_FALSE(fs::exists(output));
    }
  }
}

TEST_CASE("bad input does not create the default output directory either", "[cli][bad-input]") {
  TempDir tmp;
  const Outcome o = fracviz({(badScenes / "negative_radius.json").string()}, tmp.path());
  CHECK(o.exitCode == 2);
  CHECK_FALSE(fs::exists(tmp.path() / "output"));
}

TEST_CASE("with checkpoints the output estimate counts run.h5 twice, as it is built at the end", "[cli][bad-input]") {
  // 75 million frames of two spheres (and 300,000 event frames, as the estimate counts them),
  // run.h5 only: 12 GB, under the 20 GB limit; with checkpoints 24 GB. The scene is never run:
  // without checkpoints it would write those 12 GB.
  TempDir tmp;
  const fs::path scene = sourceDir / "tests" / "scenes" / "checkpointed_output.json";
  for (const char* flag : {"--checkpoint-every", "--until"}) {
    const Outcome o = fracviz({scene.string(), flag, "1", "-o", (tmp.path() / "out").string(), "-q"}, tmp.path());
    INFO(flag << " stderr: " << o.err);
    CHECK(o.exitCode == 2);
    CHECK(o.err.find("the outputs would take about 24 GB (base: 7.53e+07 frames (3e+05 at collision events: "
                     "output.events false leaves them out) of 2 spheres, VTK frames 0 B, run.h5 12 GB, CSV 0 B; with "
                     "checkpoints a run.h5 is held twice while it is built: 12 GB more)") != std::string::npos);
    CHECK_FALSE(fs::exists(tmp.path() / "out"));
  }
}

TEST_CASE("command line errors exit with 2", "[cli][bad-input]") {
  TempDir tmp;
  SECTION("no scene") {
    const Outcome o = fracviz({}, tmp.path());
    CHECK(o.exitCode == 2);
    CHECK(o.err.find("fracviz: ") == 0);
  }
  SECTION("unknown option") {
    const Outcome o = fracviz({goodScene.string(), "--frobnicate"}, tmp.path());
    CHECK(o.exitCode == 2);
  }
  SECTION("unknown variant: the message lists the variants") {
    const fs::path output = tmp.path() / "out";
    const Outcome o = fracviz({goodScene.string(), "--variant", "fig2_a=0.4", "-o", output.string()}, tmp.path());
    INFO("stderr: " << o.err);
    CHECK(o.exitCode == 2);
    CHECK(o.err.find("unknown variant \"fig2_a=0.4\"") != std::string::npos);
    CHECK(o.err.find("fig2_a=0.3, fig2_a=0.5") != std::string::npos);
    CHECK(o.err.find("table1_fractional") != std::string::npos);
    CHECK_FALSE(fs::exists(output));
  }
  CHECK(fs::is_empty(tmp.path()));
}

TEST_CASE("the help explains the outputs and the exit codes", "[cli]") {
  TempDir tmp;
  const Outcome o = fracviz({"--help"}, tmp.path());
  CHECK(o.exitCode == 0);
  CHECK(o.out.find("Usage:") != std::string::npos);
  CHECK(o.out.find("--variant") != std::string::npos);
  CHECK(o.out.find("summary.json") != std::string::npos);
  CHECK(o.out.find("timeseries.csv") != std::string::npos);
  CHECK(o.out.find("Exit codes") != std::string::npos);
  CHECK(o.out.find("0  success") != std::string::npos);
  CHECK(o.out.find("1  runtime failure") != std::string::npos);
  CHECK(o.out.find("2  bad input") != std::string::npos);
  CHECK(o.out.find("--force") != std::string::npos);
  CHECK(o.out.find(".fracviz-run") != std::string::npos);
  CHECK(o.out.find("run.h5") != std::string::npos);
  CHECK(o.out.find("particles_NNNNNN.vtp") != std::string::npos);
  CHECK(o.out.find("130, 143, 129  stopped by SIGINT (Ctrl-C), SIGTERM or SIGHUP") != std::string::npos);
  CHECK(o.out.find("figures/<name>.png") != std::string::npos);
  CHECK(o.out.find("--draw-only") != std::string::npos);
  CHECK(o.out.find("--frames") != std::string::npos);
  CHECK(o.out.find("The scene format, with the unit of every\nkey") != std::string::npos);  // where the units are
}

TEST_CASE("the version flag prints the project version", "[cli]") {
  TempDir tmp;
  const Outcome o = fracviz({"--version"}, tmp.path());
  CHECK(o.exitCode == 0);
  CHECK(o.out == "fracviz " FRACVIZ_VERSION "\n");
}

TEST_CASE("listing the variants writes nothing", "[cli]") {
  TempDir tmp;
  const Outcome o = fracviz({goodScene.string(), "--list-variants"}, tmp.path());
  CHECK(o.exitCode == 0);
  CHECK(o.out.rfind("fig2_a=-0.2 ", 0) == 0);
  CHECK(o.out.find("\ntable1_linear1 ") != std::string::npos);
  CHECK(std::count(o.out.begin(), o.out.end(), '\n') == 16);
  CHECK_FALSE(fs::exists(tmp.path() / "output"));
}

TEST_CASE("an output directory that cannot be created is a runtime failure (exit 1)", "[cli]") {
  TempDir tmp;
  std::ofstream(tmp.path() / "file") << "not a directory\n";
  const Outcome o = fracviz({goodScene.string(), "--variant", "fig2_a=0.3", "-q", "-o", (tmp.path() / "file" / "out").string()},
                            tmp.path());
  INFO("stderr: " << o.err);
  CHECK(o.exitCode == 1);
  CHECK(o.err.rfind("fracviz: ", 0) == 0);
}

TEST_CASE("an output directory on a filesystem that holds no files says it cannot be created", "[cli]") {
  TempDir tmp;
  if (!fs::is_directory("/proc/self")) {
    WARN("skipped: no /proc here");
    return;
  }
  const Outcome o = fracviz({goodScene.string(), "--variant", "fig2_a=0.3", "-q", "-o", "/proc/fracviz-out"}, tmp.path());
  CHECK(o.exitCode == 1);
  CHECK(o.err.rfind("fracviz: cannot create output directory /proc/fracviz-out: ", 0) == 0);
}

TEST_CASE("calibrate names the flag and its range for a value out of it, before calibrating anything", "[cli][calibrate]") {
  TempDir tmp;
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--mass", "-1"}, "fracviz: --mass: must be > 0 kg, got -1 (see fracviz --help)\n"},
      {{"--mass", "inf"}, "fracviz: --mass: must be > 0 kg, got inf (see fracviz --help)\n"},
      {{"--speed", "nan"}, "fracviz: --speed: must be > 0 m/s, got nan (see fracviz --help)\n"},
      {{"--time", "0"}, "fracviz: --time: must be > 0 s, got 0 (see fracviz --help)\n"},
      {{"--restitution", "2"}, "fracviz: --restitution: must be in (0, 1), got 2 (see fracviz --help)\n"},
      {{"--a", "5"}, "fracviz: --a: must be in (0, 1), got 5 (see fracviz --help)\n"},
      {{"--k", "-3"}, "fracviz: --k: must be > 0 kg/s^2, got -3 (see fracviz --help)\n"}};
  for (const auto& [flags, message] : cases) {
    std::vector<std::string> args{"calibrate"};
    args.insert(args.end(), flags.begin(), flags.end());
    const Outcome o = fracviz(args, tmp.path());
    CHECK(o.exitCode == 2);
    CHECK(o.err == message);
    CHECK(o.out.empty());
  }
}

TEST_CASE("calibrate --help is its own: its options, what it writes and its exit codes, not the run's", "[cli][calibrate]") {
  TempDir tmp;
  const Outcome o = fracviz({"calibrate", "--help"}, tmp.path());
  CHECK(o.exitCode == 0);
  CHECK(o.out.find("--restitution") != std::string::npos);
  CHECK(o.out.find("Writes only stdout, and FILE with --csv.") != std::string::npos);
  CHECK(o.out.find("2 a bad value (the flag is named) or a") != std::string::npos);
  CHECK(o.out.find("Checkpoint and restart") == std::string::npos);  // the run's footer
  CHECK(o.out.find("<variant>/timeseries.csv") == std::string::npos);
}

TEST_CASE("a scene without an output block writes about 200 frames, not one per step", "[cli][run]") {
  TempDir tmp;
  // 10,000 steps of two spheres colliding: one frame per step would be 10,001 of each kind.
  std::ofstream(tmp.path() / "pair.json") << R"({"name": "pair", "time": {"step": 1e-06, "duration": 0.01},
  "laws": {"spheres": {"type": "linear", "k": 5000, "c": 0.05}},
  "particles": [
    {"id": 1, "radius": 0.003, "mass": 1.4e-05, "position": [0, 0, 0], "velocity": [0.25, 0, 0]},
    {"id": 2, "radius": 0.003, "mass": 1.4e-05, "position": [0.0061, 0, 0], "velocity": [-0.25, 0, 0]}]})";
  const Outcome o = fracviz({"pair.json", "-q", "-o", "out"}, tmp.path());
  INFO("stderr: " << o.err);
  REQUIRE(o.exitCode == 0);
  std::size_t frames = 0;
  for (const auto& entry : fs::directory_iterator(tmp.path() / "out" / "base" / "frames"))
    frames += entry.path().filename().string().rfind("particles_", 0) == 0;
  CHECK(frames >= 200);  // t = 0 and every 5e-5 s up to 0.01 s, and the last state if it is not one
  CHECK(frames <= 202);
  const auto summary = nlohmann::json::parse(slurp(tmp.path() / "out" / "summary.json"));
  CHECK(summary["variants"][0]["collisions"].size() == 1);  // the collision is logged all the same
}

TEST_CASE("two variants of the two-particle scene: files and the linear1 closed form", "[cli][run]") {
  TempDir tmp;
  const fs::path output = tmp.path() / "results";
  const Outcome o = fracviz({goodScene.string(), "--variant", "fig2_a=0.3", "--variant", "table1_linear1", "--quiet",
                             "-o", output.string()},
                            tmp.path());
  INFO("stderr: " << o.err);
  REQUIRE(o.exitCode == 0);
  CHECK(o.out.empty());  // --quiet
  CHECK(o.err.empty());

  for (const char* variant : {"fig2_a=0.3", "table1_linear1"}) {
    INFO(variant);
    CHECK(fs::is_regular_file(output / variant / "timeseries.csv"));
    CHECK(fs::is_regular_file(output / variant / "collisions.csv"));
    CHECK(fs::is_regular_file(output / variant / "scene.json"));
    CHECK(slurp(output / variant / "timeseries.csv").rfind("time,pair,overlap,normal_velocity,normal_force,in_collision\n", 0) == 0);
    CHECK(slurp(output / variant / "collisions.csv").rfind("id,first,second,with_wall,t_begin,t_end,", 0) == 0);
    // The 3D outputs too (docs/output-format.md; read back in tests/test_output_vtk_hdf5.cpp).
    CHECK(fs::is_regular_file(output / variant / "run.h5"));
    CHECK(fs::is_regular_file(output / variant / "frames" / "particles.pvd"));
    CHECK(fs::is_regular_file(output / variant / "frames" / "contacts.pvd"));
    CHECK(fs::is_regular_file(output / variant / "frames" / "walls.vtp"));
    CHECK(fs::is_regular_file(output / variant / "frames" / "particles_000000.vtp"));
    CHECK(fs::is_regular_file(output / variant / "frames" / "contacts_000000.vtp"));
  }
  CHECK_FALSE(fs::exists(output / "table1_linear2"));  // not selected
  REQUIRE(fs::is_regular_file(output / "summary.json"));
  CHECK_FALSE(anyPartialFile(output));

  const nlohmann::json summary = nlohmann::json::parse(slurp(output / "summary.json"));
  CHECK(summary["scene"] == "two_particle");
  CHECK(summary["version"] == FRACVIZ_VERSION);
  CHECK(summary["complete"] == true);
  REQUIRE(summary["variants"].size() == 2);
  CHECK(summary["variants"][0]["complete"] == true);
  CHECK(summary["variants"][0]["time_reached"].get<double>() == Approx(1.2e-3).epsilon(1e-9));
  CHECK(summary["variants"][0]["name"] == "fig2_a=0.3");
  const nlohmann::json& linear1 = summary["variants"][1];
  REQUIRE(linear1["name"] == "table1_linear1");
  REQUIRE(linear1["collisions"].size() == 1);
  const nlohmann::json& c = linear1["collisions"][0];
  CHECK(c["pair"] == "1-2");
  CHECK(c["end_criterion"] == "overlap-closed(eq24)");
  CHECK(c["outcome"] == "rebound");
  CHECK(c["t_begin"].get<double>() == Approx(1.23e-5).epsilon(1e-6));

  // Linear law with tension: t_c = pi / omega_d, e = exp(-gamma t_c).
  const double m = 7.06858e-6, k = 7316, damping = 0.0979;
  const double gamma = damping / (2 * m);
  const double omegaD = std::sqrt(k / m - gamma * gamma);
  const double tc = std::numbers::pi / omegaD;
  const double e = std::exp(-gamma * tc);
  CHECK(tc == Approx(1e-4).epsilon(0.01));
  CHECK(e == Approx(0.5).epsilon(0.01));
  CHECK(c["collisional_time"].get<double>() == Approx(1e-4).epsilon(0.01));
  CHECK(c["restitution"].get<double>() == Approx(0.5).epsilon(0.01));
  CHECK(c["collisional_time"].get<double>() == Approx(tc).epsilon(0.01));
  CHECK(c["restitution"].get<double>() == Approx(e).epsilon(0.01));

  // The time series starts at t = 0 with the traced pair apart, and the resolved scene is runnable.
  const std::string series = slurp(output / "table1_linear1" / "timeseries.csv");
  CHECK(series.find("\n0,1-2,-6.1499999999999") != std::string::npos);
  const nlohmann::json resolved = nlohmann::json::parse(slurp(output / "table1_linear1" / "scene.json"));
  CHECK(resolved["laws"]["spheres"]["type"] == "linear");
  CHECK(resolved["particles"].size() == 2);  // written before the run lets the document's particles go
  CHECK_FALSE(resolved.contains("variants"));
}

TEST_CASE("without --quiet one line per finished variant goes to stdout", "[cli][run]") {
  TempDir tmp;
  const Outcome o = fracviz({goodScene.string(), "--variant", "table1_linear2"}, tmp.path());
  INFO("stderr: " << o.err);
  REQUIRE(o.exitCode == 0);
  CHECK(o.out.rfind("table1_linear2: 1 collision, ", 0) == 0);
  CHECK(o.out.find(" steps") != std::string::npos);
  CHECK(o.err.empty());  // stderr is not a terminal: no progress bar
  CHECK(fs::is_regular_file(tmp.path() / "output" / "two_particle" / "summary.json"));
  CHECK(fs::is_regular_file(tmp.path() / "output" / "two_particle" / "table1_linear2" / "timeseries.csv"));
}

TEST_CASE("a non-empty output directory is an error without --force, --force replaces its content", "[cli][force]") {
  TempDir tmp;
  const fs::path output = tmp.path() / "out";
  const std::vector<std::string> run{goodScene.string(), "--variant", "table1_linear2", "-q", "-o", output.string()};
  REQUIRE(fracviz(run, tmp.path()).exitCode == 0);
  const std::string summary = slurp(output / "summary.json");
  std::ofstream(output / "stray.txt") << "left from before\n";

  SECTION("without --force: exit 2 before anything runs, the directory is untouched") {
    const Outcome o = fracviz(run, tmp.path());
    INFO("stderr: " << o.err);
    CHECK(o.exitCode == 2);
    CHECK(o.err == "fracviz: output directory " + output.string() + " is not empty; use --force to replace its content\n");
    CHECK(fs::is_regular_file(output / "stray.txt"));
    CHECK(slurp(output / "summary.json") == summary);
  }
  SECTION("the default directory output/<scene name> too") {
    const std::vector<std::string> again{goodScene.string(), "--variant", "table1_linear2", "-q"};
    REQUIRE(fracviz(again, tmp.path()).exitCode == 0);
    const Outcome o = fracviz(again, tmp.path());
    CHECK(o.exitCode == 2);
    CHECK(o.err.find("output directory output/two_particle is not empty; use --force") != std::string::npos);
    CHECK(fracviz({goodScene.string(), "--variant", "table1_linear2", "-q", "--force"}, tmp.path()).exitCode == 0);
  }
  SECTION("with --force: only what fracviz wrote goes, and a stray file stops it before anything is removed") {
    std::vector<std::string> forced = run;
    forced.push_back("--force");
    Outcome o = fracviz(forced, tmp.path());
    CHECK(o.exitCode == 2);
    CHECK(o.err == "fracviz: --force: refusing to clear output directory " + output.string() +
                       ": it holds stray.txt, which fracviz did not write; move them elsewhere first\n");
    CHECK(fs::is_regular_file(output / "stray.txt"));
    CHECK(slurp(output / "summary.json") == summary);
    fs::remove(output / "stray.txt");
    forced[2] = "table1_linear1";  // another variant: the old one's folder goes with the rest
    o = fracviz(forced, tmp.path());
    INFO("stderr: " << o.err);
    CHECK(o.exitCode == 0);
    CHECK_FALSE(fs::exists(output / "table1_linear2"));
    CHECK(fs::is_regular_file(output / "table1_linear1" / "run.h5"));
    CHECK_FALSE(anyPartialFile(output));
  }
  SECTION("--force with a bad scene: exit 2 and nothing is removed (the scene is checked first)") {
    const Outcome o = fracviz({(badScenes / "negative_radius.json").string(), "-q", "-o", output.string(), "--force"}, tmp.path());
    CHECK(o.exitCode == 2);
    CHECK(fs::is_regular_file(output / "stray.txt"));
    CHECK(fs::is_regular_file(output / "summary.json"));
  }
  SECTION("--force refuses to clear a directory holding the scene file or the current directory") {
    fs::copy_file(goodScene, output / "scene_copy.json");
    Outcome o = fracviz({(output / "scene_copy.json").string(), "--variant", "table1_linear2", "-q", "-o", output.string(),
                         "--force"},
                        tmp.path());
    CHECK(o.exitCode == 2);
    CHECK(o.err.find("refusing to clear output directory") != std::string::npos);
    CHECK(fs::is_regular_file(output / "scene_copy.json"));
    o = fracviz({goodScene.string(), "--variant", "table1_linear2", "-q", "-o", ".", "--force"}, output);
    CHECK(o.exitCode == 2);
    CHECK(o.err.find("it is the current directory") != std::string::npos);
    CHECK(fs::is_regular_file(output / "stray.txt"));
  }
  SECTION("an empty existing directory needs no --force") {
    const fs::path empty = tmp.path() / "empty";
    fs::create_directory(empty);
    CHECK(fracviz({goodScene.string(), "--variant", "table1_linear2", "-q", "-o", empty.string()}, tmp.path()).exitCode == 0);
  }
}

TEST_CASE("fracviz calibrate prints Table 1, writes its CSV, and refuses an unreachable target", "[cli][calibrate]") {
  TempDir tmp;
  const fs::path csv = tmp.path() / "table1.csv";
  const Outcome o = fracviz({"calibrate", "--csv", csv.string()}, tmp.path());
  INFO("stderr: " << o.err);
  REQUIRE(o.exitCode == 0);
  CHECK(o.out.find("linear1      k = 7316.02 kg/s^2, c = 0.0979913 kg/s") != std::string::npos);
  CHECK(o.out.find("hysteretic   k1 = 3924.23 kg/s^2, k2 = 15696.9 kg/s^2") != std::string::npos);
  const std::string table = slurp(csv);
  CHECK(table.rfind("law,coefficient,value,unit,collisional_time,restitution\n", 0) == 0);
  CHECK(table.find("\nfractional,a,0.3196") != std::string::npos);

  const Outcome bad = fracviz({"calibrate", "--restitution", "1.2"}, tmp.path());
  CHECK(bad.exitCode == 2);
  CHECK(bad.err.find("restitution: must be in (0, 1)") != std::string::npos);
}

TEST_CASE("a column study writes the energy lost per law and np, np = 1 loses 1 - e^2", "[cli][run][column]") {
  TempDir tmp;
  const fs::path scene = tmp.path() / "column.json";
  std::ofstream(scene) << R"({"name": "column_small", "study": "column",
    "column": {"radius": 0.0015, "mass": 1.41e-5, "speed": 0.5, "counts": {"from": 1, "to": 3}, "timeStep": 2e-6},
    "calibration": {"collisionalTime": 1e-4, "restitution": 0.945},
    "laws": [{"name": "linear", "type": "linear"}, {"name": "ed", "type": "event-driven"}]})";
  const fs::path output = tmp.path() / "out";
  const Outcome o = fracviz({scene.string(), "-q", "-o", output.string()}, tmp.path());
  INFO("stderr: " << o.err);
  REQUIRE(o.exitCode == 0);
  const std::string rows = slurp(output / "energy_lost.csv");
  CHECK(rows.rfind("law,np,energy_lost,collisions,largest_cluster,settle_time,settled\n", 0) == 0);
  CHECK(std::count(rows.begin(), rows.end(), '\n') == 7);  // header + 2 laws x 3 counts
  const nlohmann::json summary = nlohmann::json::parse(slurp(output / "summary.json"));
  CHECK(summary["complete"] == true);
  REQUIRE(summary["laws"].size() == 2);
  for (const auto& law : summary["laws"]) {
    INFO(law["name"]);
    CHECK(law["energy_lost"][0].get<double>() == Approx(1 - 0.945 * 0.945).epsilon(0.01));
    CHECK(law["energy_lost"][2].get<double>() > 0);
  }
  CHECK(summary["laws"][1]["energy_lost"][2].get<double>() > summary["laws"][0]["energy_lost"][2].get<double>());
  CHECK(fs::is_regular_file(output / "calibration.csv"));
  // Variants do not apply to a study.
  const Outcome withVariant = fracviz({scene.string(), "--variant", "x", "-o", (tmp.path() / "o2").string()}, tmp.path());
  CHECK(withVariant.exitCode == 2);
  CHECK(withVariant.err.find("a column study has no variants") != std::string::npos);
}

TEST_CASE("the five-particle scene ends every collision and writes its particle and local-frame series", "[cli][run][friction]") {
  TempDir tmp;
  const fs::path output = tmp.path() / "five";
  const Outcome o = fracviz({(sourceDir / "scenes" / "five_particle.json").string(), "--variant", "a=0.01", "-q", "-o",
                             output.string()},
                            tmp.path());
  INFO("stderr: " << o.err);
  REQUIRE(o.exitCode == 0);
  const fs::path dir = output / "a=0.01";
  const std::string log = slurp(dir / "collisions.csv");
  CHECK(log.find("unfinished") == std::string::npos);
  double begin15 = -1;  // particles 1 and 5 collide: the t_begin of their row
  std::istringstream rows(log);
  for (std::string row; std::getline(rows, row);) {
    const std::vector<std::string> field = fracviz_test::csvFields(row);
    if (field.size() > 4 && field[1] == "1" && field[2] == "5") begin15 = std::stod(field[4]);
  }
  REQUIRE(begin15 > 0);
  const std::string particles = slurp(dir / "particles.csv");
  CHECK(particles.rfind("time,id,x,y,z,vx,vy,vz,wx,wy,wz\n", 0) == 0);
  CHECK((std::count(particles.begin(), particles.end(), '\n') - 1) % 5 == 0);  // five spheres per frame
  const std::string local = slurp(dir / "local_frame.csv");
  const std::string header = "time,pair,w_xi,w_eta,w_zeta\n";
  REQUIRE(local.rfind(header, 0) == 0);
  // From the 1-5 begin on: its first row is the first frame (every 1e-4 s) at or after t_b.
  const double first = std::stod(local.substr(header.size()));
  CHECK(first >= begin15);
  CHECK(first - begin15 < 1e-4);
  CHECK(std::count(local.begin(), local.end(), '\n') > 10);
}

TEST_CASE("figures: drawn after the run from its files, skipped without their variants, redrawn by --draw-only",
          "[cli][figures]") {
  TempDir tmp;
  const fs::path output = tmp.path() / "results";
  std::vector<std::string> table1{goodScene.string(), "-o", output.string()};
  for (const char* v : {"table1_linear1", "table1_linear2", "table1_nonlinear", "table1_hysteretic", "table1_fractional"})
    table1.insert(table1.end(), {"--variant", v});

  SECTION("a run draws the figures whose variants all ran, and says which it skipped") {
    const Outcome o = fracviz(table1, tmp.path());
    INFO("stdout: " << o.out << "stderr: " << o.err);
    REQUIRE(o.exitCode == 0);
    CHECK(o.out.find("fig2_fractional_alpha: not drawn, variant fig2_a=-0.2 was not run") != std::string::npos);
    CHECK(o.out.find("figures/fig4_laws.png drawn in ") != std::string::npos);
    CHECK(fs::file_size(output / "figures" / "fig4_laws.png") > 10000);
    CHECK_FALSE(fs::exists(output / "figures" / "fig2_fractional_alpha.png"));
    // The CSV holds the run's numbers: linear1's overlap at t = 0 is the first row of its time series.
    std::istringstream series(slurp(output / "table1_linear1" / "timeseries.csv"));
    std::string header, time, pair, overlapAtStart;
    std::getline(series, header);
    std::getline(series, time, ',');
    std::getline(series, pair, ',');
    std::getline(series, overlapAtStart, ',');  // time,pair,overlap,...
    REQUIRE(time == "0");
    CHECK(slurp(output / "figures" / "fig4_laws.csv")
              .find("\"overlap\",\"time (s)\",\"overlap (m)\",\"linear1\",0," + overlapAtStart + "\n") != std::string::npos);
  }
  SECTION("--no-figures draws nothing; --draw-only then draws from the results and runs nothing") {
    table1.push_back("--no-figures");
    REQUIRE(fracviz(table1, tmp.path()).exitCode == 0);
    CHECK_FALSE(fs::exists(output / "figures"));
    const std::string summary = slurp(output / "summary.json");
    const Outcome o = fracviz({goodScene.string(), "-o", output.string(), "--draw-only"}, tmp.path());
    INFO("stdout: " << o.out << "stderr: " << o.err);
    REQUIRE(o.exitCode == 0);
    CHECK(fs::is_regular_file(output / "figures" / "fig4_laws.png"));
    CHECK(fs::is_regular_file(output / "figures" / "fig4_laws.csv"));
    CHECK(o.out.find("fig3_maps: not drawn, variant fig2_a=-0.2 has no results in " + output.string()) != std::string::npos);
    CHECK(slurp(output / "summary.json") == summary);  // nothing ran
    CHECK_FALSE(fs::exists(output / "fig2_a=0.3"));
  }
  SECTION("--draw-only without results, a bad --frame-size and --no-figures with --draw-only are bad input") {
    const Outcome none = fracviz({goodScene.string(), "-o", (tmp.path() / "none").string(), "--draw-only"}, tmp.path());
    CHECK(none.exitCode == 2);
    CHECK(none.err.find("--draw-only: " + (tmp.path() / "none").string() + " holds no results") != std::string::npos);
    const Outcome size = fracviz({goodScene.string(), "-o", output.string(), "--frames", "--frame-size", "big"}, tmp.path());
    CHECK(size.exitCode == 2);
    CHECK(size.err.find("--frame-size: expected WIDTHxHEIGHT in pixels, 16..8192 each, got 'big'") != std::string::npos);
    const Outcome both = fracviz({goodScene.string(), "-o", output.string(), "--draw-only", "--no-figures"}, tmp.path());
    CHECK(both.exitCode == 2);
    CHECK(both.err.find("--draw-only with --no-figures draws nothing (add --frames") != std::string::npos);
    const Outcome format = fracviz({goodScene.string(), "-o", output.string(), "--vtk-format", "vtk"}, tmp.path());
    CHECK(format.exitCode == 2);
    CHECK(format.err.find("--vtk-format: must be vtp or vtu, got 'vtk'") != std::string::npos);
    const Outcome pictures = fracviz({goodScene.string(), "-o", output.string(), "--movie-frames", "10"}, tmp.path());
    CHECK(pictures.exitCode == 2);
    CHECK(pictures.err.find("--movie-frames: without --movie there is no movie") != std::string::npos);
    const Outcome zero = fracviz({goodScene.string(), "-o", output.string(), "--movie", "--movie-frames", "0"}, tmp.path());
    CHECK(zero.exitCode == 2);
    CHECK(zero.err.find("--movie-frames: must be an integer from 1 to 1000000, got 0") != std::string::npos);
    CHECK_FALSE(fs::exists(output));
  }
}

TEST_CASE("a time step coarser than a tenth of the collisional time is warned about, naming both", "[cli][run]") {
  TempDir tmp;
  // time.step 2e-5 s against the Table 1 fractional law's t_c = 1e-4 s: 5 steps per collision.
  const Outcome coarse = fracviz({(sourceDir / "tests" / "scenes" / "coarse_step.json").string(), "-q", "-o",
                                  (tmp.path() / "coarse").string()},
                                 tmp.path());
  INFO("stderr: " << coarse.err);
  CHECK(coarse.exitCode == 0);
  CHECK(coarse.err.rfind("fracviz: warning: variant base: time.step 2e-05 s is more than 1/10 of the collisional time 9.99e-05 s "
                         "of its lightest pair (m_eff = 7.07e-06 kg at 0.5 m/s)",
                         0) == 0);
  // The paper scene's 2e-6 s resolves it by 50 steps: no warning.
  const Outcome fine = fracviz({goodScene.string(), "--variant", "table1_fractional", "-q", "-o", (tmp.path() / "fine").string()},
                               tmp.path());
  CHECK(fine.exitCode == 0);
  CHECK(fine.err.empty());
}

TEST_CASE("an overlap past a radius: warned once per pair and counted in summary.json, or an error that names the pair",
          "[cli][run]") {
  // At a = 0.97 the five-particle scene's pairs 1-3 and 1-5 overlap by more than the radii of
  // spheres 3 (7 mm) and 5 (9 mm).
  TempDir tmp;
  SECTION("warn (the default)") {
    const fs::path output = tmp.path() / "warned";
    const Outcome o = fracviz({(sourceDir / "scenes" / "five_particle.json").string(), "--variant", "a=0.97", "-q",
                               "--no-figures", "-o", output.string()},
                              tmp.path());
    INFO("stderr: " << o.err);
    REQUIRE(o.exitCode == 0);
    auto count = [&](const std::string& what) {
      std::size_t n = 0;
      for (std::size_t at = o.err.find(what); at != std::string::npos; at = o.err.find(what, at + 1)) ++n;
      return n;
    };
    CHECK(count("fracviz: warning: variant a=0.97: spheres 1 and 3 overlap by") == 1);
    CHECK(count("more than the radius 0.007 m of sphere 3") == 1);
    CHECK(count("fracviz: warning: variant a=0.97: spheres 1 and 5 overlap by") == 1);
    CHECK(count("fracviz: warning:") == 2);
    const auto summary = nlohmann::json::parse(slurp(output / "summary.json"));
    const auto& variant = summary.at("variants").at(0);
    CHECK(variant.at("collisions_beyond_radius") == 2);
    std::vector<std::string> beyond;
    for (const auto& c : variant.at("collisions"))
      if (c.at("beyond_radius") == true) beyond.push_back(c.at("pair").get<std::string>());
    CHECK(beyond == std::vector<std::string>{"1-3", "1-5"});
  }
  SECTION("error") {
    auto scene = nlohmann::json::parse(slurp(sourceDir / "scenes" / "five_particle.json"));
    scene["collision"] = {{"overlapBeyondRadius", "error"}};
    const fs::path file = tmp.path() / "strict.json";
    std::ofstream(file) << scene.dump();
    const Outcome o = fracviz({file.string(), "--variant", "a=0.97", "-q", "--no-figures", "-o",
                               (tmp.path() / "strict").string()},
                              tmp.path());
    INFO("stderr: " << o.err);
    CHECK(o.exitCode == 1);
    CHECK(o.err.find("variant a=0.97 failed at t = ") != std::string::npos);
    CHECK(o.err.find("spheres 1 and 3 overlap by") != std::string::npos);
    CHECK(o.err.find("(collision.overlapBeyondRadius: error)") != std::string::npos);
  }
}
