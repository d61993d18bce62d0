// Signals and standard output: a stop completes every file whatever further signals arrive,
// SIGHUP stops like SIGTERM, a process killed outright leaves a summary that does not claim a
// finished scene, a stdout that cannot be written is an error exit (not a kill), and a column
// study stops inside a column.
#include "safety/Safety.hpp"

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

using namespace safety;
using nlohmann::json;

namespace {

// A run of about a minute (two spheres for 2 s of simulated time, few outputs), stopped long before.
std::string longScene() {
  return R"({"name": "long", "time": {"step": 1e-06, "duration": 2},
  "laws": {"spheres": {"type": "linear", "k": 5000, "c": 0.05}},
  "particles": [
    {"id": 1, "radius": 0.003, "mass": 1.4e-05, "position": [0, 0, 0], "velocity": [0.25, 0, 0]},
    {"id": 2, "radius": 0.003, "mass": 1.4e-05, "position": [0.0061, 0, 0], "velocity": [-0.25, 0, 0]}],
  "output": {"every": 20000}})";
}

// Two variants: `short` (2,000 steps) then `long` (the minute above).
std::string twoVariantScene(double secondDuration = 2) {
  return R"({"name": "two", "time": {"step": 1e-06, "duration": 0.002},
  "laws": {"spheres": {"type": "linear", "k": 5000, "c": 0.05}},
  "particles": [
    {"id": 1, "radius": 0.003, "mass": 1.4e-05, "position": [0, 0, 0], "velocity": [0.25, 0, 0]},
    {"id": 2, "radius": 0.003, "mass": 1.4e-05, "position": [0.0061, 0, 0], "velocity": [-0.25, 0, 0]}],
  "output": {"every": 1000},
  "variants": [{"name": "short", "description": "first", "set": {}},
               {"name": "long", "description": "second", "set": {"time": {"duration": )" +
         std::to_string(secondDuration) + R"(}}}]})";
}

json readJson(const fs::path& file) { return json::parse(slurp(file), nullptr, false); }

// Starts the long scene into cwd/out and returns once its run has stepped a while (its files
// exist, so the stop handlers are installed).
pid_t startLongRun(const fs::path& cwd) {
  writeFile(cwd / "scene.json", longScene());
  const pid_t pid = start({"scene.json", "-q", "-o", "out"}, cwd);
  REQUIRE(waitFor([&] { return fs::exists(cwd / "out" / "base" / "timeseries.csv.partial"); }, 30));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  return pid;
}

// Whether `signal` is still pending for `pid` (not yet taken by it): /proc/<pid>/status.
bool pending(pid_t pid, int signal) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  const unsigned long long bit = 1ull << (signal - 1);
  for (std::string line; std::getline(status, line);)
    if ((line.starts_with("SigPnd:") || line.starts_with("ShdPnd:")) && (std::stoull(line.substr(7), nullptr, 16) & bit))
      return true;
  return false;
}

void requireStoppedCleanly(const fs::path& cwd, int status, int code, const char* name) {
  const std::string err = slurp(cwd / "stderr.txt");
  INFO("stderr: " << err);
  REQUIRE(WIFEXITED(status));  // not killed by a signal
  CHECK(WEXITSTATUS(status) == code);
  CHECK(err.find(std::string("stopped by ") + name) != std::string::npos);
  CHECK(partialFiles(cwd / "out").empty());
  const json summary = readJson(cwd / "out" / "summary.json");
  REQUIRE(summary.is_object());
  CHECK(summary["complete"] == false);
  REQUIRE(summary["variants"].size() == 1);
  CHECK(summary["variants"][0]["complete"] == false);
  CHECK(summary["variants"][0]["time_reached"].get<double>() > 0);
  CHECK(fs::exists(cwd / "out" / "base" / "timeseries.csv"));
}

}  // namespace

TEST_CASE("signals: further signals during the orderly stop do not cut it short; the first one names the exit",
          "[safety][signals]") {
  TempDir tmp;
  const pid_t pid = startLongRun(tmp.path());
  // As `timeout` and a closing terminal do: one signal and then more, before the files are complete.
  // Once the first is taken, fracviz is frozen so that the others surely arrive during its stop (not
  // after its exit, and not together with the first: pending signals are taken lowest number first).
  kill(pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (pending(pid, SIGTERM) && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();  // no sleep: its stop is short
  kill(pid, SIGSTOP);
  for (const int later : {SIGTERM, SIGINT, SIGHUP}) kill(pid, later);
  kill(pid, SIGCONT);
  const int status = waitStatusWithin(pid, 30);
  requireStoppedCleanly(tmp.path(), status, 143, "SIGTERM");
}

TEST_CASE("signals: SIGHUP stops a run as SIGTERM does, exit 129", "[safety][signals]") {
  TempDir tmp;
  const pid_t pid = startLongRun(tmp.path());
  kill(pid, SIGHUP);
  const int status = waitStatusWithin(pid, 30);
  requireStoppedCleanly(tmp.path(), status, 129, "SIGHUP");
}

TEST_CASE("signals: killed outright in the second variant, summary.json says incomplete and lists the variant "
          "still pending",
          "[safety][signals][summary]") {
  TempDir tmp;
  writeFile(tmp.path() / "scene.json", twoVariantScene());
  const pid_t pid = start({"scene.json", "-q", "-o", "out"}, tmp.path());
  REQUIRE(waitFor([&] { return fs::exists(tmp.path() / "out" / "long" / "timeseries.csv.partial"); }, 30));
  kill(pid, SIGKILL);
  REQUIRE(waitExit(pid) == 128 + SIGKILL);
  const json summary = readJson(tmp.path() / "out" / "summary.json");
  INFO(summary.dump(2));
  REQUIRE(summary.is_object());
  CHECK(summary["complete"] == false);
  REQUIRE(summary["variants"].size() == 2);
  CHECK(summary["variants"][0]["name"] == "short");
  CHECK(summary["variants"][0]["complete"] == true);
  CHECK(summary["variants"][0]["steps"] == 2001);  // measured: 2,000 steps, one of them split at a collision event
  CHECK(summary["variants"][0]["time_reached"] == 0.002);
  CHECK(summary["variants"][1]["name"] == "long");
  CHECK(summary["variants"][1]["complete"] == false);
  CHECK(summary["variants"][1]["pending"] == true);
}

TEST_CASE("stdout: a full disk (/dev/full) is an error exit naming stdout; the run's files are complete",
          "[safety][stdout]") {
  TempDir tmp;
  writeFile(tmp.path() / "scene.json", pairScene());
  const int full = open("/dev/full", O_WRONLY);
  REQUIRE(full >= 0);
  const int status = runWithStdout({"scene.json", "-o", "out"}, tmp.path(), full);
  close(full);
  const std::string err = slurp(tmp.path() / "stderr.txt");
  INFO("stderr: " << err);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);
  CHECK(err.find("stdout") != std::string::npos);
  CHECK(err.find("cannot write to stdout") != std::string::npos);
  const json summary = readJson(tmp.path() / "out" / "summary.json");
  REQUIRE(summary.is_object());
  CHECK(summary["complete"] == true);
  CHECK(partialFiles(tmp.path() / "out").empty());
}

TEST_CASE("stdout: a reader that went away (fracviz scene.json | true) is an error exit, not a kill halfway "
          "through the variants",
          "[safety][stdout][summary]") {
  TempDir tmp;
  writeFile(tmp.path() / "scene.json", twoVariantScene(0.002));
  int ends[2];
  REQUIRE(pipe(ends) == 0);
  close(ends[0]);  // nobody reads: the first line fracviz prints meets EPIPE (SIGPIPE by default)
  const int status = runWithStdout({"scene.json", "-o", "out"}, tmp.path(), ends[1]);
  close(ends[1]);
  const std::string err = slurp(tmp.path() / "stderr.txt");
  INFO("stderr: " << err);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);
  CHECK(err.find("cannot write to stdout") != std::string::npos);
  const json summary = readJson(tmp.path() / "out" / "summary.json");
  INFO(summary.dump(2));
  REQUIRE(summary.is_object());
  CHECK(summary["complete"] == true);
  REQUIRE(summary["variants"].size() == 2);
  CHECK(summary["variants"][0]["complete"] == true);
  CHECK(summary["variants"][1]["complete"] == true);
  CHECK(partialFiles(tmp.path() / "out").empty());
}

TEST_CASE("signals: a column study of 1000 spheres stops on SIGINT inside its column, exit 130 within seconds",
          "[safety][signals][column]") {
  TempDir tmp;
  writeFile(tmp.path() / "column.json", R"({"name": "column_big", "study": "column",
  "column": {"radius": 0.0015, "mass": 1.41e-05, "speed": 0.5, "counts": {"from": 1000, "to": 1000},
             "timeStep": 2e-06, "maxTime": 1.0},
  "calibration": {"collisionalTime": 0.0001, "restitution": 0.945},
  "laws": [{"name": "linear", "type": "linear"}]})");
  const pid_t pid = start({"column.json", "-q", "-o", "out"}, tmp.path());
  // calibration.csv is written before the first column.
  REQUIRE(waitFor([&] { return fs::exists(tmp.path() / "out" / "calibration.csv"); }, 30));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // inside the column
  const auto sent = std::chrono::steady_clock::now();
  kill(pid, SIGINT);
  const int status = waitStatusWithin(pid, 10);  // the column alone takes more than a minute
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  const std::string err = slurp(tmp.path() / "stderr.txt");
  INFO("stderr: " << err << "; exited " << took << " s after SIGINT");
  REQUIRE(status != -1);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 130);
  CHECK(err == "fracviz: stopped by SIGINT: law linear at np = 1000; energy_lost.csv holds the columns finished before "
               "it, and summary.json says complete = false\n");
  const json summary = readJson(tmp.path() / "out" / "summary.json");
  REQUIRE(summary.is_object());
  CHECK(summary["complete"] == false);
  CHECK(partialFiles(tmp.path() / "out").empty());
}
