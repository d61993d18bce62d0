#pragma once
// Running a validated scene into an output directory (docs/scenes.md, "What a run writes"):
//   DIR/summary.json, and per run DIR/<variant>/timeseries.csv, collisions.csv, scene.json.
#include "scene/Scene.hpp"

#include <filesystem>
#include <ostream>
#include <string>

namespace fracviz {

struct RunOptions {
  std::filesystem::path outputDir;
  bool quiet = false;      // no progress bar, no per-variant lines
  std::string version;     // written into summary.json
};

// Runs every run of `scene` in order. When not quiet, writes one line per finished run to `report`.
// A failure (the engine's std::runtime_error, an I/O error) is rethrown as std::runtime_error naming
// the variant and the simulated time; files of the runs finished before it stay complete.
void runScene(const SceneSpec& scene, const RunOptions& options, std::ostream& report);

}  // namespace fracviz
