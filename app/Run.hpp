#pragma once
// Running a validated scene into an output directory (docs/scenes.md, "What a run writes"):
//   DIR/summary.json, and per run DIR/<variant>/timeseries.csv, collisions.csv, scene.json,
//   frames/ (VTK polydata and .pvd collections) and run.h5 (docs/output-format.md).
#include "scene/Scene.hpp"

#include <csignal>
#include <filesystem>
#include <ostream>
#include <string>

namespace fracviz {

struct RunOptions {
  std::filesystem::path outputDir;
  bool quiet = false;      // no progress bar, no per-variant lines
  std::string version;     // written into summary.json and run.h5
  // Checked between steps: non-zero stops the run cleanly (StopSignal.hpp). May be null.
  const volatile std::sig_atomic_t* stop = nullptr;
};

// How far runScene got.
struct RunResult {
  bool complete = true;  // false: stopped by *options.stop
  std::string variant;   // the variant that was stopped
  double time = 0;       // the simulated time it reached
};

// Runs every run of `scene` in order, stepping each World to its duration. When not quiet, writes
// one line per finished run to `report`. If *options.stop becomes non-zero, the current run stops
// after its step, every file is closed and committed with complete = false, and no further run starts.
// A failure (the engine's std::runtime_error, an I/O error) is rethrown as std::runtime_error naming
// the variant and the simulated time; files of the runs finished before it stay complete.
RunResult runScene(const SceneSpec& scene, const RunOptions& options, std::ostream& report);

}  // namespace fracviz
