// --force and the output folder: fracviz clears only a folder it wrote itself, and only the files
// of its own layout, and never a folder that holds the user's place (/, home, the current
// directory or its parents, the scene's folder).
#include "safety/Safety.hpp"

#include <catch2/catch.hpp>

using namespace safety;

TEST_CASE("a folder fracviz did not write is refused by --force, its content named, nothing touched",
          "[safety][force]") {
  TempDir tmp;
  writeFile(tmp.path() / "scene.json", pairScene());
  const fs::path precious = tmp.path() / "thesis";
  fs::create_directories(precious / ".ssh");
  fs::create_directories(precious / "docs");
  writeFile(precious / ".ssh" / "id", "private key\n");
  writeFile(precious / "docs" / "thesis.tex", "\\begin{document}\n");
  const auto before = fingerprint(precious);
  const fs::path elsewhere = tmp.path() / "elsewhere";
  fs::create_directory(elsewhere);
  const Outcome o = fracviz({(tmp.path() / "scene.json").string(), "-q", "-o", precious.string(), "--force"}, elsewhere);
  INFO("stderr: " << o.err);
  CHECK(o.exitCode == 2);
  CHECK(o.err.find("fracviz did not write") != std::string::npos);
  CHECK(o.err.find(".ssh") != std::string::npos);
  CHECK(fingerprint(precious) == before);
}

namespace {

// `command` run by a shell that first enters `dir`/gone and removes it, so that the current
// directory no longer exists; its exit code (or -1 if it did not exit) and stderr.
std::pair<int, std::string> inDeletedDirectory(const fs::path& dir, const std::string& command) {
  fs::create_directory(dir / "gone");
  const fs::path err = dir / "err.txt";
  const std::string line = "cd " + fracviz_test::quoted((dir / "gone").string()) + " && rmdir ../gone && exec " + command +
                           " 2>" + fracviz_test::quoted(err.string());
  const int status = std::system(line.c_str());
  std::pair<int, std::string> result{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(err)};
  fs::remove(err);
  return result;
}

// The scene file `name`.json in `dir`, `duration` seconds of the pair scene.
fs::path sceneIn(const fs::path& dir, const std::string& name, double duration = 0.002) {
  const fs::path file = dir / (name + ".json");
  writeFile(file, pairScene(name, duration));
  return file;
}

}  // namespace

TEST_CASE("the root folder with --force with the current directory deleted is refused, nothing touched", "[safety][force]") {
  if (geteuid() != 0) {
    WARN("skipped: needs root, to run fracviz as the unprivileged user nobody (so a failure could delete nothing)");
    return;
  }
  const std::string asNobody = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
  if (std::system((asNobody + FRACVIZ_EXE + " --version >/dev/null 2>&1").c_str()) != 0) {
    WARN("skipped: the user nobody cannot run " FRACVIZ_EXE " (a folder on its path is closed to others)");
    return;
  }
  TempDir tmp;
  const fs::path scene = sceneIn(tmp.path(), "pair");
  fs::permissions(tmp.path(), fs::perms::owner_all | fs::perms::others_read | fs::perms::others_exec);
  const auto before = fingerprint(tmp.path());
  // fracviz as nobody there, so that a failure of the guards could delete nothing.
  const auto [code, err] = inDeletedDirectory(tmp.path(), asNobody + FRACVIZ_EXE + " " +
                                                              fracviz_test::quoted(scene.string()) + " -q -o / --force");
  INFO("stderr: " << err);
  CHECK(code == 2);
  CHECK(err.find("--force: refusing to clear output directory /:") != std::string::npos);
  CHECK(fingerprint(tmp.path()) == before);
}

TEST_CASE("with the current directory deleted, --force refuses even a folder fracviz wrote", "[safety][force]") {
  TempDir tmp;
  const fs::path scene = sceneIn(tmp.path(), "pair"), output = tmp.path() / "out";
  REQUIRE(fracviz({scene.string(), "-q", "-o", output.string()}, tmp.path()).exitCode == 0);
  const auto before = fingerprint(output);
  const auto [code, err] = inDeletedDirectory(tmp.path(), std::string(FRACVIZ_EXE) + " " + fracviz_test::quoted(scene.string()) +
                                                              " -q -o " + fracviz_test::quoted(output.string()) + " --force");
  INFO("stderr: " << err);
  CHECK(code == 2);
  CHECK(err.find("the current directory cannot be resolved") != std::string::npos);
  CHECK(fingerprint(output) == before);
}

TEST_CASE("a run folder is refused by --force when it holds anything beside the run's own files", "[safety][force]") {
  TempDir tmp;
  const fs::path scene = sceneIn(tmp.path(), "pair"), output = tmp.path() / "out";
  REQUIRE(fracviz({scene.string(), "-q", "-o", output.string()}, tmp.path()).exitCode == 0);
  REQUIRE(fs::is_regular_file(output / ".fracviz-run"));
  REQUIRE(fs::is_regular_file(output / "base" / "frames" / "particles_000000.vtp"));
  const std::vector<std::string> forced{scene.string(), "-q", "-o", output.string(), "--force"};
  SECTION("a note among the frames") {
    writeFile(output / "base" / "frames" / "notes.txt", "my notes\n");
    const auto before = fingerprint(output);
    const Outcome o = fracviz(forced, tmp.path());
    CHECK(o.exitCode == 2);
    CHECK(o.err.find("it holds base/frames/notes.txt, which fracviz did not write") != std::string::npos);
    CHECK(fingerprint(output) == before);
  }
  SECTION("a link to a folder outside, and a folder named like a variant of another run") {
    fs::create_directory(tmp.path() / "data");
    writeFile(tmp.path() / "data" / "keep.txt", "keep\n");
    fs::create_directory_symlink(tmp.path() / "data", output / "base" / "data");
    fs::create_directory(output / "other");
    const auto before = fingerprint(output);
    const Outcome o = fracviz(forced, tmp.path());
    CHECK(o.exitCode == 2);
    CHECK(o.err.find("base/data") != std::string::npos);
    CHECK(o.err.find("other") != std::string::npos);
    CHECK(fingerprint(output) == before);
    CHECK(slurp(tmp.path() / "data" / "keep.txt") == "keep\n");
  }
  SECTION("a marker that is a link is refused, not followed") {
    const fs::path elsewhere = tmp.path() / "elsewhere.txt";
    writeFile(elsewhere, "not a marker\n");
    fs::remove(output / ".fracviz-run");
    fs::create_symlink(elsewhere, output / ".fracviz-run");
    const Outcome o = fracviz(forced, tmp.path());
    CHECK(o.exitCode == 2);
    CHECK(o.err.find(".fracviz-run is a symbolic link") != std::string::npos);
    CHECK(slurp(elsewhere) == "not a marker\n");
    CHECK(fs::is_regular_file(output / "summary.json"));
  }
  SECTION("with only the run's own files, --force clears and runs again") {
    const std::string marker = slurp(output / ".fracviz-run");
    const Outcome o = fracviz(forced, tmp.path());
    INFO("stderr: " << o.err);
    CHECK(o.exitCode == 0);
    CHECK(fs::is_regular_file(output / "base" / "run.h5"));
    CHECK(slurp(output / ".fracviz-run") != marker);  // a new run id
  }
}

TEST_CASE("an -o value that looks like an option, or is empty, is refused and creates nothing", "[safety][cli]") {
  TempDir tmp;
  const fs::path scene = sceneIn(tmp.path(), "pair");
  Outcome o = fracviz({scene.string(), "-q", "-o", "--force"}, tmp.path());
  CHECK(o.exitCode == 2);
  CHECK(o.err.find("--output: expected a folder, got the option-like '--force'") != std::string::npos);
  o = fracviz({scene.string(), "-q", "-o", ""}, tmp.path());
  CHECK(o.exitCode == 2);
  CHECK(o.err.find("--output: an empty folder name") != std::string::npos);
  CHECK(fingerprint(tmp.path()) == std::map<std::string, std::string>{{"pair.json", std::to_string(fs::file_size(scene)) + " bytes"}});
}

TEST_CASE("a second run into a folder in use is refused naming the process, and changes nothing", "[safety][lock]") {
  TempDir tmp;
  const fs::path scene = sceneIn(tmp.path(), "pair", 0.05), output = tmp.path() / "out";
  const pid_t first = start({scene.string(), "-q", "-o", output.string()}, tmp.path());
  const std::string holder = "process " + std::to_string(first) + "\n";
  REQUIRE(waitFor([&] { return slurp(output / ".fracviz-run").find(holder) != std::string::npos; }));
  // Frozen while the second runs try, so that it surely holds the folder then: unfrozen, it may
  // finish its short run before a second process has started.
  kill(first, SIGSTOP);
  fs::create_directory(tmp.path() / "second");
  for (const bool force : {false, true}) {
    std::vector<std::string> args{scene.string(), "-q", "-o", output.string()};
    if (force) args.push_back("--force");
    const Outcome o = fracviz(args, tmp.path() / "second");
    INFO("stderr: " << o.err);
    CHECK(o.exitCode == 2);
    CHECK(o.err.find("is in use by process " + std::to_string(first)) != std::string::npos);
  }
  kill(first, SIGCONT);
  CHECK(waitExit(first) == 0);
  const std::string summary = slurp(output / "summary.json");
  CHECK(summary.find("\"complete\": true") != std::string::npos);
}

TEST_CASE("two runs started at once into one new folder: one runs, the other is refused", "[safety][lock]") {
  TempDir tmp;
  const fs::path scene = sceneIn(tmp.path(), "pair", 0.02);
  for (int trial = 0; trial < 10; ++trial) {
    const fs::path output = tmp.path() / ("out" + std::to_string(trial));
    fs::create_directories(tmp.path() / "a");
    fs::create_directories(tmp.path() / "b");
    const pid_t a = start({scene.string(), "-q", "-o", output.string()}, tmp.path() / "a");
    const pid_t b = start({scene.string(), "-q", "-o", output.string()}, tmp.path() / "b");
    const int codeA = waitExit(a), codeB = waitExit(b);
    INFO("trial " << trial << ": exit codes " << codeA << ", " << codeB << "; stderr " << slurp(tmp.path() / "a" / "stderr.txt")
                  << " | " << slurp(tmp.path() / "b" / "stderr.txt"));
    CHECK(std::min(codeA, codeB) == 0);
    CHECK(std::max(codeA, codeB) == 2);
    const std::string loser = slurp(tmp.path() / (codeA == 2 ? "a" : "b") / "stderr.txt");
    CHECK((loser.find("is in use by") != std::string::npos || loser.find("is not empty") != std::string::npos));
    CHECK(slurp(output / "summary.json").find("\"complete\": true") != std::string::npos);
    CHECK(fs::is_regular_file(output / "base" / "collisions.csv"));
  }
}
