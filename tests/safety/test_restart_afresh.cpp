// A restart whose checkpoint lies between two variants runs the second afresh, and clears its
// folder as --force clears: only the files fracviz wrote there (RunFolder::clearVariant).
#include "results/CheckpointFile.hpp"
#include "safety/Safety.hpp"

#include <catch2/catch.hpp>

using namespace safety;

TEST_CASE("a restart that runs a variant afresh leaves a file fracviz did not write in its folder", "[safety][restart]") {
  TempDir tmp;
  const fs::path scene = sourceDir / "scenes" / "two_particle.json", out = tmp.path() / "out";
  REQUIRE(safety::fracviz({scene.string(), "-o", out.string(), "-q", "--no-figures", "--variant", "table1_hysteretic", "--variant",
                   "table1_fractional", "--until", "0.0005"},
                  tmp.path())
              .exitCode == 0);
  // The checkpoint as a run killed between its two variants leaves it: the second starts afresh.
  fracviz::Checkpoint boundary = fracviz::readCheckpoint(out / "checkpoint.h5");
  boundary.variantIndex = 1;
  boundary.variant = "table1_fractional";
  boundary.time = 0;
  boundary.engine.clear();
  boundary.outputs.clear();
  boundary.files.clear();
  fs::create_directories(out / "table1_fractional" / "frames");
  writeFile(out / "table1_fractional" / "frames" / "particles_000999.vtp", "<VTKFile");
  writeFile(out / "table1_fractional" / "notes.txt", "mine\n");
  fracviz::writeCheckpoint(out / "checkpoint.h5", boundary);
  const auto before = fingerprint(out / "table1_fractional");
  const Outcome o = safety::fracviz({"--restart", (out / "checkpoint.h5").string(), "-q", "--no-figures"}, tmp.path());
  INFO("stderr: " << o.err);
  CHECK(o.exitCode == 1);
  CHECK(o.err.find("cannot run variant table1_fractional afresh: " + (out / "table1_fractional" / "notes.txt").string()) !=
        std::string::npos);
  CHECK(fingerprint(out / "table1_fractional") == before);
}
