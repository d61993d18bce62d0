// --checkpoint-every, --until and --restart at the command line (docs/scenes.md, "Checkpoint and restart"):
// what a stopped run leaves, that a checkpoint which does not fit is refused before anything is
// touched, and the restart of a run stopped between two variants. (Bit-identical continuation of
// whole scenes: tests/restart_test.sh; of the engine alone: test_checkpoint_state.cpp.)
#include "RunFracviz.hpp"
#include "TempDir.hpp"
#include "results/CheckpointFile.hpp"

#include <catch2/catch.hpp>
#include <hdf5.h>
#include <nlohmann/json.hpp>

#include <algorithm>

namespace fs = std::filesystem;
constexpr auto run = &fracviz_test::fracviz;  // "fracviz" is the project's namespace here
using fracviz_test::slurp;

namespace {

const fs::path sourceDir = FRACVIZ_SOURCE_DIR;
const fs::path twoParticle = sourceDir / "scenes" / "two_particle.json";

// The hysteretic and fractional head-on collisions of Table 1, stopped at t = 0.0005 s in the first.
fracviz_test::Outcome stopped(const TempDir& dir) {
  return run({twoParticle.string(), "-o", "out", "--no-figures", "--variant", "table1_hysteretic", "--variant",
                  "table1_fractional", "--until", "0.0005"},
                 dir.path());
}

// Bytes of every file under `dir` (but run.h5 files when `withHdf5` is false).
std::uintmax_t treeSize(const fs::path& dir, bool withHdf5 = true) {
  std::uintmax_t bytes = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir))
    if (entry.is_regular_file() && (withHdf5 || entry.path().extension() != ".h5")) bytes += entry.file_size();
  return bytes;
}

}  // namespace

TEST_CASE("a run stopped by --until leaves a checkpoint that names its scene, variant and time") {
  TempDir dir;
  const auto o = stopped(dir);
  REQUIRE(o.exitCode == 0);
  CHECK_THAT(o.out, Catch::Contains("stopped at t = 0.0005 s in variant table1_hysteretic (--until); continue with: "
                                    "fracviz --restart out/checkpoint.h5"));
  const fracviz::Checkpoint c = fracviz::readCheckpoint(dir.path() / "out" / "checkpoint.h5");
  CHECK(c.version == FRACVIZ_VERSION);
  CHECK(c.sceneSource == twoParticle.string());
  CHECK(c.sceneText == slurp(twoParticle));
  CHECK(c.selection == std::vector<std::string>{"table1_hysteretic", "table1_fractional"});
  CHECK(c.variantIndex == 0);
  CHECK(c.variant == "table1_hysteretic");
  CHECK(c.time == Approx(0.0005).margin(2e-6));  // the first step at or after 0.0005 s
  CHECK(c.time >= 0.0005 * (1 - 1e-9));
  CHECK(c.checkpointEvery == 0);
  CHECK(c.engine.size() > 100);
  CHECK(c.outputs.size() > 20);
  const auto summary = nlohmann::json::parse(slurp(dir.path() / "out" / "summary.json"));
  CHECK(summary["complete"] == false);
  CHECK(summary["variants"][0]["complete"] == false);
  REQUIRE(summary["variants"].size() == 2);  // the second variant never started: listed as pending
  CHECK(summary["variants"][1]["name"] == "table1_fractional");
  CHECK(summary["variants"][1]["pending"] == true);
  CHECK_FALSE(fs::exists(dir.path() / "out" / "table1_fractional"));
}

TEST_CASE("a restart from a checkpoint written between two variants runs the second afresh") {
  TempDir dir;
  REQUIRE(run({twoParticle.string(), "-o", "whole", "-q", "--no-figures", "--variant", "table1_hysteretic",
                   "--variant", "table1_fractional"},
                  dir.path())
              .exitCode == 0);
  // What a run killed just after its first variant leaves: the first variant complete, some of
  // the second written, and the checkpoint written between the two ("run 2 of 2, from its start";
  // made here from a stop checkpoint of the same scene, with the run's state left out).
  REQUIRE(stopped(dir).exitCode == 0);
  fracviz::Checkpoint boundary = fracviz::readCheckpoint(dir.path() / "out" / "checkpoint.h5");
  boundary.variantIndex = 1;
  boundary.variant = "table1_fractional";
  boundary.time = 0;
  boundary.engine.clear();
  boundary.outputs.clear();
  nlohmann::ordered_json before = nlohmann::ordered_json::parse(slurp(dir.path() / "whole" / "summary.json"));
  before["variants"].erase(1);
  boundary.summary = before.dump();
  fs::remove_all(dir.path() / "out" / "table1_hysteretic");
  fs::copy(dir.path() / "whole" / "table1_hysteretic", dir.path() / "out" / "table1_hysteretic", fs::copy_options::recursive);
  fs::create_directories(dir.path() / "out" / "table1_fractional" / "frames");
  std::ofstream(dir.path() / "out" / "table1_fractional" / "timeseries.csv.partial") << "time,pair\n0,1-2";
  std::ofstream(dir.path() / "out" / "table1_fractional" / "frames" / "particles_000999.vtp") << "<VTKFile";
  fracviz::writeCheckpoint(dir.path() / "out" / "checkpoint.h5", boundary);

  const auto o = run({"--restart", "out/checkpoint.h5", "-q", "--no-figures"}, dir.path());
  REQUIRE(o.exitCode == 0);
  CHECK_FALSE(fs::exists(dir.path() / "out" / "checkpoint.h5"));
  CHECK_FALSE(fs::exists(dir.path() / "out" / "table1_fractional" / "frames" / "particles_000999.vtp"));
  for (const char* file : {"summary.json", "table1_fractional/timeseries.csv", "table1_fractional/collisions.csv",
                           "table1_fractional/frames/particles.pvd", "table1_fractional/frames/particles_000100.vtp"})
    CHECK(slurp(dir.path() / "out" / file) == slurp(dir.path() / "whole" / file));
  CHECK(treeSize(dir.path() / "out" / "table1_fractional") == treeSize(dir.path() / "whole" / "table1_fractional"));
}

TEST_CASE("checkpoints change nothing that a run writes") {
  TempDir dir;
  const std::vector<std::string> scene{twoParticle.string(), "-q", "--no-figures", "--variant", "table1_fractional"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = scene;
    args.insert(args.end(), extra.begin(), extra.end());
    return run(args, dir.path()).exitCode;
  };
  REQUIRE(with({"-o", "plain"}) == 0);
  REQUIRE(with({"-o", "checkpointed", "--checkpoint-every", "2e-5"}) == 0);  // 60 checkpoints
  for (const char* file : {"timeseries.csv", "collisions.csv", "frames/particles.pvd", "frames/particles_000100.vtp",
                           "frames/contacts_000100.vtp"})
    CHECK(slurp(dir.path() / "plain" / "table1_fractional" / file) ==
          slurp(dir.path() / "checkpointed" / "table1_fractional" / file));
  // run.h5's bytes differ (with checkpoints it is built from pieces at the end, so HDF5 places its
  // chunks elsewhere); its datasets and attributes do not.
  CHECK(treeSize(dir.path() / "plain", false) == treeSize(dir.path() / "checkpointed", false));
  if (fs::exists("/usr/bin/h5diff"))
    CHECK(std::system(("/usr/bin/h5diff " + (dir.path() / "plain/table1_fractional/run.h5").string() + " " +
                       (dir.path() / "checkpointed/table1_fractional/run.h5").string() + " >/dev/null")
                          .c_str()) == 0);
}

TEST_CASE("restarting refuses, with exit 2 and nothing touched, what it cannot continue") {
  TempDir dir;
  REQUIRE(stopped(dir).exitCode == 0);
  const fs::path checkpoint = dir.path() / "out" / "checkpoint.h5";
  const std::uintmax_t before = treeSize(dir.path() / "out");
  const std::string summary = slurp(dir.path() / "out" / "summary.json");
  auto refused = [&](const std::vector<std::string>& args, const std::string& message) {
    const auto o = run(args, dir.path());
    CHECK(o.exitCode == 2);
    CHECK_THAT(o.err, Catch::Contains(message));
    CHECK(treeSize(dir.path() / "out") == before);
    CHECK(slurp(dir.path() / "out" / "summary.json") == summary);
  };

  SECTION("a missing file") { refused({"--restart", "out/nothing.h5"}, "cannot restart from out/nothing.h5: no such file"); }
  SECTION("a file that is not HDF5") {
    fs::copy_file(twoParticle, dir.path() / "scene.h5");
    refused({"--restart", "scene.h5"}, "cannot restart from scene.h5: not an HDF5 file");
  }
  SECTION("an HDF5 file that is not a checkpoint") {
    refused({"--restart", "out/table1_hysteretic/run.h5"}, "an HDF5 file, but not a fracviz checkpoint");
  }
  SECTION("another build") {
    fracviz::Checkpoint c = fracviz::readCheckpoint(checkpoint);
    c.version = "0.0.1";
    fracviz::writeCheckpoint(dir.path() / "other.h5", c);
    refused({"--restart", "other.h5"}, "it was written by fracviz 0.0.1");
    refused({"--restart", "other.h5"}, "a bit-identical continuation needs the same build");
  }
  SECTION("an engine state that does not fit the scene") {
    fracviz::Checkpoint c = fracviz::readCheckpoint(checkpoint);
    c.engine.resize(c.engine.size() / 2);
    fracviz::writeCheckpoint(dir.path() / "cut.h5", c);
    refused({"--restart", "cut.h5"}, "cannot restart from cut.h5: the engine state ends early");
  }
  SECTION("a checkpoint with a dataset or an attribute removed: named, with no HDF5 reason") {
    // What is missing is the whole story: the message must not end in HDF5's ": HDF5 error".
    auto without = [&](const char* copy, auto&& remove) {
      fs::copy_file(checkpoint, dir.path() / copy);
      const hid_t f = H5Fopen((dir.path() / copy).c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      REQUIRE(f >= 0);
      REQUIRE(remove(f) >= 0);
      REQUIRE(H5Fclose(f) >= 0);
    };
    without("no_outputs.h5", [](hid_t f) { return H5Ldelete(f, "outputs", H5P_DEFAULT); });
    without("no_time.h5", [](hid_t f) { return H5Adelete(f, "time"); });
    for (const auto& [file, message] : {std::pair{"no_outputs.h5", "cannot restart from no_outputs.h5: no dataset outputs\n"},
                                        std::pair{"no_time.h5", "cannot restart from no_time.h5: no attribute time\n"}}) {
      refused({"--restart", file}, message);
      CHECK_THAT(run({"--restart", file}, dir.path()).err, !Catch::Contains("HDF5 error"));
    }
  }
  SECTION("a damaged file: the checksum finds it") {
    std::string bytes = slurp(checkpoint);
    const auto at = bytes.find("DLRW");  // the engine state's first tag, stored little-endian
    REQUIRE(at != std::string::npos);
    bytes[at + 200] = static_cast<char>(bytes[at + 200] ^ 0x10);
    std::ofstream(dir.path() / "damaged.h5", std::ios::binary) << bytes;
    refused({"--restart", "damaged.h5"}, "cannot restart from damaged.h5: engine");
  }
  SECTION("a scene, an output folder or variants besides the checkpoint") {
    refused({twoParticle.string(), "--restart", "out/checkpoint.h5"}, "leave out SCENE.json");
    refused({"--restart", "out/checkpoint.h5", "-o", "elsewhere"}, "leave out --output");
    refused({"--restart", "out/checkpoint.h5", "--variant", "table1_fractional"}, "leave out --variant");
  }
  SECTION("checkpoint intervals and stop times that are not times") {
    for (const char* value : {"0", "-1", "nan", "inf"}) {
      refused({twoParticle.string(), "-o", "new", "--checkpoint-every", value}, "--checkpoint-every: must be a time > 0");
      refused({twoParticle.string(), "-o", "new", "--until", value}, "--until: must be a time > 0");
    }
    CHECK_FALSE(fs::exists(dir.path() / "new"));
  }
  SECTION("a column study") {
    refused({(sourceDir / "tests" / "scenes" / "column_small.json").string(), "-o", "new", "--checkpoint-every", "0.1"},
            "--checkpoint-every: a column study is not checkpointed");
    CHECK_FALSE(fs::exists(dir.path() / "new"));
  }
}
