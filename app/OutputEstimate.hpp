#pragma once
// How much a scene's runs will write, estimated before anything runs, so that a scene that would
// fill the disk is refused up front (docs/scenes.md, "Large outputs"). The estimate counts the
// regular frames (output.every / everyTime; not the event frames, which depend on the run) and
// the measured bytes per frame and per sphere of each output; it is right to within a factor of
// about two, which is what a refusal needs.
#include "scene/Scene.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace fracviz {

struct OutputEstimate {
  double bytes = 0;     // all runs
  double frames = 0;    // all runs
  std::string largest;  // the run writing most, and what of it: "base: 2.1e6 frames, VTK 17 GB, run.h5 1.6 GB"
};

OutputEstimate estimateOutput(const SceneSpec& scene);

// The largest estimate written without --large-output: 20 GB, or the free space of the
// filesystem that will hold `outputDir` if that is less.
double outputLimit(const std::filesystem::path& outputDir);

// "38 GB", "512 MB", "12 kB" (decimal units).
std::string bytesText(double bytes);

}  // namespace fracviz
