// A full disk: whichever file the disk fills up on, fracviz exits 1 with the file and the system's
// reason, never on a signal, and leaves no .partial file; with checkpoints it keeps what the last
// checkpoint needs, so that the run restarts once there is room.
#include "safety/Safety.hpp"

#include <catch2/catch.hpp>

using namespace safety;

namespace {

constexpr std::uintmax_t kB = 1024;

// The fill levels of a disk of `size` bytes: fine steps near empty, where the last files of a run
// (run.h5's close, collisions.csv, summary.json) meet the full disk, coarse ones up to `size` less
// `free`, where the first do.
std::vector<std::uintmax_t> fillLevels(std::uintmax_t size, std::uintmax_t free) {
  std::vector<std::uintmax_t> levels;
  for (std::uintmax_t fill = 0; fill + free <= size; fill += fill < 64 * kB ? 8 * kB : 48 * kB) levels.push_back(fill);
  return levels;
}

}  // namespace

TEST_CASE("a full disk ends the run with exit 1 naming the file, never a crash, and no .partial is left",
          "[safety][disk-full]") {
  // The pair's 0.004 s write about 580 kB on a tmpfs (44 VTK frame pairs, run.h5, CSV): more than the disk.
  SmallDisk disk(560 * kB);
  if (!disk.skipReason.empty()) {
    WARN(disk.skipReason);
    return;
  }
  TempDir tmp;
  writeFile(tmp.path() / "scene.json", pairScene("pair", 0.004));
  const std::vector<std::uintmax_t> levels = fillLevels(560 * kB, 48 * kB);
  REQUIRE(levels.size() >= 12);
  std::map<std::string, int> files;  // the files the disk filled up on, to see that the levels reach many
  for (const std::uintmax_t fill : levels) {
    const fs::path filler = disk.path() / "filler", out = disk.path() / "out";
    if (fill > 0) fillFile(filler, fill);
    // --large-output: the estimate would refuse the run for want of room, before anything is written.
    const Outcome o = fracviz({"scene.json", "-q", "-o", out.string(), "--large-output"}, tmp.path());
    INFO("filled " << fill / kB << " kB: exit " << o.exitCode << ", stderr: " << o.err);
    CHECK(o.exitCode == 1);
    CHECK(o.err.find("No space left on device") != std::string::npos);
    CHECK(o.err.find(out.string()) != std::string::npos);
    CHECK(partialFiles(disk.path()).empty());
    const std::size_t at = o.err.find(out.string());
    if (at != std::string::npos) {
      std::string file = o.err.substr(at + out.string().size());
      file = file.substr(0, file.find(':'));
      for (char& c : file)
        if (c >= '0' && c <= '9') c = 'N';
      ++files[file];
    }
    fs::remove_all(out);
    fs::remove(filler);
  }
  std::string reached;
  for (const auto& [file, count] : files) reached += file + " ";
  INFO("full on: " << reached);
  CHECK(files.size() >= 3);
}

TEST_CASE("a full disk with checkpoints keeps what the checkpoint needs: the run restarts once there is room",
          "[safety][disk-full][restart]") {
  // The run with checkpoints needs about 1 MB at its end (run.h5 twice; each of its 8 pieces, of 5
  // frames of 2 spheres, is mostly the 18 datasets' headers and chunk indexes).
  SmallDisk disk(1056 * kB);
  if (!disk.skipReason.empty()) {
    WARN(disk.skipReason);
    return;
  }
  TempDir tmp;
  writeFile(tmp.path() / "scene.json", pairScene("pair", 0.004));
  const std::vector<std::string> flags{"-q", "--checkpoint-every", "0.0005", "--large-output"};
  auto run = [&](const fs::path& out, std::vector<std::string> args) {
    args.insert(args.begin(), {"scene.json", "-o", out.string()});
    args.insert(args.end(), flags.begin(), flags.end());
    return fracviz(args, tmp.path());
  };
  const fs::path reference = tmp.path() / "reference";
  REQUIRE(run(reference, {}).exitCode == 0);

  int restarted = 0;
  // Ten levels, from the disk filling up as run.h5 is built at the end to its filling up at the
  // first checkpoint: some full at a frame, some at a checkpoint (the one before is then restarted).
  for (std::uintmax_t fill = 112 * kB; fill + 64 * kB <= 1056 * kB; fill += 96 * kB) {
    const fs::path filler = disk.path() / "filler", out = disk.path() / "out";
    if (fill > 0) fillFile(filler, fill);
    const Outcome full = run(out, {});
    INFO("filled " << fill / kB << " kB: exit " << full.exitCode << ", stderr: " << full.err);
    if (full.exitCode == 0) {  // it fitted
      fs::remove_all(out);
      fs::remove(filler);
      continue;
    }
    CHECK(full.exitCode == 1);
    CHECK(full.err.find("No space left on device") != std::string::npos);
    fs::remove(filler);
    if (fs::exists(out / "checkpoint.h5")) {  // the disk filled up after a checkpoint: it restarts
      CHECK(full.err.find("--restart " + (out / "checkpoint.h5").string()) != std::string::npos);
      const Outcome restart = fracviz({"--restart", (out / "checkpoint.h5").string(), "-q"}, tmp.path());
      INFO("restart: exit " << restart.exitCode << ", stderr: " << restart.err);
      CHECK(restart.exitCode == 0);
      for (const char* file : {"collisions.csv", "timeseries.csv"}) {
        INFO(file);
        CHECK(slurp(out / "base" / file) == slurp(reference / "base" / file));
      }
      CHECK(partialFiles(out).empty());
      ++restarted;
    } else {
      CHECK(partialFiles(disk.path()).empty());
    }
    fs::remove_all(out);
  }
  CHECK(restarted >= 4);
}
