// A checkpoint belongs to its run: --restart continues only in the folder of the run that wrote it,
// with the files it continues at least as long as it recorded, and only one restart at a time.
// Every refusal happens before anything in the folder is touched.
#include "safety/Safety.hpp"

#include <catch2/catch.hpp>

#include <initializer_list>
#include <string>

using namespace safety;

namespace {

// A run of the pair scene `name` into `output`, stopped at t = 1 ms with a checkpoint.
void stoppedRun(const fs::path& dir, const std::string& name, const fs::path& output, double duration = 0.004) {
  const fs::path scene = dir / (name + ".json");
  writeFile(scene, pairScene(name, duration));
  const Outcome o = fracviz({scene.string(), "-q", "-o", output.string(), "--until", "0.001"}, dir);
  INFO("stderr: " << o.err);
  REQUIRE(o.exitCode == 0);
  REQUIRE(fs::is_regular_file(output / "checkpoint.h5"));
}

// --restart from the checkpoint in `output`: refused with exit 2 and a message holding each of
// `expected`, and nothing in `output` changed, its summary included.
void expectRefusedRestart(const fs::path& dir, const fs::path& output, std::initializer_list<std::string> expected) {
  const auto before = fingerprint(output);
  const std::string summary = slurp(output / "summary.json");
  const Outcome o = fracviz({"--restart", (output / "checkpoint.h5").string(), "-q"}, dir);
  INFO("stderr: " << o.err);
  CHECK(o.exitCode == 2);
  for (const std::string& text : expected) CHECK(o.err.find(text) != std::string::npos);
  CHECK(fingerprint(output) == before);
  CHECK(slurp(output / "summary.json") == summary);
}

}  // namespace

TEST_CASE("a checkpoint copied into another run's folder is refused, and nothing there changes", "[safety][restart]") {
  TempDir tmp;
  const fs::path one = tmp.path() / "one", two = tmp.path() / "two";
  stoppedRun(tmp.path(), "first", one);
  stoppedRun(tmp.path(), "second", two, 0.003);  // another scene, the same variant name "base"
  fs::copy_file(one / "checkpoint.h5", two / "checkpoint.h5", fs::copy_options::overwrite_existing);
  expectRefusedRestart(tmp.path(), two, {"it was copied from another run's folder"});
}

TEST_CASE("a restart whose files are shorter than the checkpoint recorded is refused before it touches them",
          "[safety][restart]") {
  TempDir tmp;
  const fs::path output = tmp.path() / "out";
  stoppedRun(tmp.path(), "pair", output);
  const fs::path series = output / "base" / "timeseries.csv";
  REQUIRE(fs::is_regular_file(series));
  fs::resize_file(series, fs::file_size(series) / 2);
  expectRefusedRestart(tmp.path(), output, {"base/timeseries.csv has ", "the folder's files are not the checkpoint's"});
}

TEST_CASE("a restart in a folder without its marker is refused", "[safety][restart]") {
  TempDir tmp;
  const fs::path output = tmp.path() / "out";
  stoppedRun(tmp.path(), "pair", output);
  fs::remove(output / ".fracviz-run");
  expectRefusedRestart(tmp.path(), output, {"has no .fracviz-run file"});
}

TEST_CASE("two restarts of one checkpoint at once: the second is refused naming the first, which completes",
          "[safety][restart][lock]") {
  TempDir tmp;
  const fs::path output = tmp.path() / "out", whole = tmp.path() / "whole";
  const fs::path scene = tmp.path() / "pair.json";
  writeFile(scene, pairScene("pair", 0.05));
  REQUIRE(fracviz({scene.string(), "-q", "-o", output.string(), "--until", "0.001"}, tmp.path()).exitCode == 0);
  fs::create_directory(tmp.path() / "first");
  const pid_t first = start({"--restart", (output / "checkpoint.h5").string(), "-q"}, tmp.path() / "first");
  const std::string holder = "process " + std::to_string(first) + "\n";
  REQUIRE(waitFor([&] { return slurp(output / ".fracviz-run").find(holder) != std::string::npos; }));
  kill(first, SIGSTOP);  // so that it surely still holds the folder while the second restart tries
  const Outcome o = fracviz({"--restart", (output / "checkpoint.h5").string(), "-q"}, tmp.path());
  INFO("stderr: " << o.err);
  CHECK(o.exitCode == 2);
  CHECK(o.err.find("is in use by process " + std::to_string(first)) != std::string::npos);
  kill(first, SIGCONT);
  CHECK(waitExit(first) == 0);
  REQUIRE(fracviz({scene.string(), "-q", "-o", whole.string()}, tmp.path()).exitCode == 0);
  CHECK(slurp(output / "base" / "collisions.csv") == slurp(whole / "base" / "collisions.csv"));
  CHECK(slurp(output / "base" / "timeseries.csv") == slurp(whole / "base" / "timeseries.csv"));
}

TEST_CASE("drawing with --draw-only happens only into a folder a fracviz run wrote", "[safety][draw]") {
  TempDir tmp;
  fs::create_directory(tmp.path() / "mine");
  writeFile(tmp.path() / "mine" / "summary.json", "{}\n");
  const fs::path scene = tmp.path() / "pair.json";
  writeFile(scene, pairScene());
  const auto before = fingerprint(tmp.path() / "mine");
  const Outcome o = fracviz({scene.string(), "-q", "-o", (tmp.path() / "mine").string(), "--draw-only"}, tmp.path());
  CHECK(o.exitCode == 2);
  CHECK(o.err.find("holds no results of a fracviz run") != std::string::npos);
  CHECK(fingerprint(tmp.path() / "mine") == before);
}
