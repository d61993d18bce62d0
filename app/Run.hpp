#pragma once
// Running a validated scene into an output directory (docs/scenes.md, "What a run writes"):
//   DIR/summary.json, and per run DIR/<variant>/timeseries.csv, collisions.csv, scene.json,
//   frames/ (VTK polydata and .pvd collections) and run.h5 (docs/output-format.md).
#include "results/CheckpointFile.hpp"
#include "results/RunFolder.hpp"
#include "scene/Scene.hpp"

#include <csignal>
#include <filesystem>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

namespace fracviz {

struct RunOptions {
  std::filesystem::path outputDir;
  // The claimed, locked output folder (app/OutputDirectory): its run id goes into checkpoints, and
  // a variant started afresh on --restart is cleared through it.
  RunFolder* folder = nullptr;
  bool quiet = false;      // no progress bar, no per-variant lines
  std::string version;     // written into summary.json and run.h5
  // Checked between steps: non-zero stops the run cleanly (StopSignal.hpp). May be null.
  const volatile std::sig_atomic_t* stop = nullptr;
  bool stopRequested() const { return stop != nullptr && *stop != 0; }
  int threads = 0;         // the packing engine's threads (0: OpenMP's default); the event engine has one

  // Checkpoints (docs/scenes.md, "Checkpoint and restart"), written to outputDir/checkpoint.h5:
  // every `checkpointEvery` seconds of simulated time (0: never), after each run but the last, and
  // when the run is stopped (a signal, `until`) if checkpointing is on. The file is removed once
  // every run is complete.
  double checkpointEvery = 0;
  bool checkpointOnStop = false;
  // Stop, as after a signal, at the first step at or after this simulated time (--until).
  double until = std::numeric_limits<double>::infinity();
  // What a checkpoint records of the scene: the file's text as it was run and the --variant names.
  std::string sceneSource, sceneText;
  std::vector<std::string> selection;
  // --restart: continue from this checkpoint (its scene and selection gave `scene`). May be null.
  const Checkpoint* resume = nullptr;
};

// How far runScene got.
struct RunResult {
  bool complete = true;  // false: stopped by *options.stop or at options.until
  std::string variant;   // the variant that was stopped
  double time = 0;       // the simulated time it reached
  bool untilReached = false;  // stopped at options.until (not by a signal)
  bool checkpointed = false;  // a checkpoint was written where it stopped
};

// Runs every run of `scene` in order, stepping each World to its duration. When not quiet, writes
// one line per finished run to `report`. If *options.stop becomes non-zero, the current run stops
// after its step, every file is closed and committed with complete = false, and no further run starts.
// A failure (the engine's std::runtime_error, an I/O error) is rethrown as std::runtime_error naming
// the variant and the simulated time; files of the runs finished before it stay complete.
// With options.resume, the runs before the checkpoint's are skipped (their files are complete), the
// checkpoint's run continues from its state and files, and the runs after it follow.
// Each run's resolved document goes to its scene.json (and run.h5) before its engine is built, and
// its "particles" are then taken out of RunSpec::resolved unless one of scene.figures draws from that run.
RunResult runScene(SceneSpec& scene, const RunOptions& options, std::ostream& report);

}  // namespace fracviz
