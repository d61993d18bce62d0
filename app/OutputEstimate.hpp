#pragma once
// How much a scene's runs will write, estimated before anything runs, so that a scene that would
// fill the disk is refused up front (docs/scenes.md, "Large outputs"). The estimate counts the
// regular frames (output.every / everyTime), the event frames (output.events, event engine) at the
// rate of events of a crowd colliding from the start, since their number depends on the run, and
// the measured bytes per frame and per sphere of each output: right to within a factor of about
// two for the regular frames, and more than most scenes write at events. With checkpoints, each
// run.h5 is built at its run's end from run.h5.partial and the pieces written after each
// checkpoint, which are removed only then (docs/output-format.md): for that moment the disk holds
// the run's run.h5 twice, so the largest run.h5 counts once more.
#include "scene/Scene.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace fracviz {

struct OutputEstimate {
  double bytes = 0;     // the most the disk holds at once: all runs, and with checkpoints `rebuilt`
  double frames = 0;    // all runs
  double rebuilt = 0;   // with checkpoints: the largest run.h5, held twice while it is built; else 0
  // The run writing most, and what of it:
  // "base: 2.1e6 frames (1e6 at collision events ...) of 256 spheres, VTK frames 17 GB, ...".
  std::string largest;
};

OutputEstimate estimateOutput(const SceneSpec& scene, bool checkpoints);

// The largest estimate written without --large-output: 20 GB, or the free space of the
// filesystem that will hold `outputDir` if that is less.
double outputLimit(const std::filesystem::path& outputDir);

// "38 GB", "512 MB", "12 kB" (decimal units).
std::string bytesText(double bytes);

}  // namespace fracviz
