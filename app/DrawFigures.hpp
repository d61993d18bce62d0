#pragma once
// After the runs: the scene's figures (docs/figures.md) drawn from the result files into
// DIR/figures/<name>.png and .csv, with --frames every VTK frame of every variant drawn to
// DIR/<variant>/frames/frame_NNNNNN.png, and with --movie each variant's DIR/<variant>/movie.ogv.
#include "scene/Scene.hpp"

#include <cstddef>
#include <filesystem>
#include <ostream>

namespace fracviz {

struct DrawOptions {
  std::filesystem::path outputDir;
  bool quiet = false;   // no progress bar and no per-figure lines
  bool frames = false;  // --frames: the frame sequences too
  bool movie = false;   // --movie: each variant's movie too
  std::size_t moviePictures = 0;  // --movie-frames; 0: render::MovieOptions's default
  int frameWidth = 1280, frameHeight = 720;
};

// Draws every figure of `scene` whose variants all ran (are in scene.runs and have a directory in
// outputDir); a figure that needs a variant not run (--variant) is skipped with a line saying so. When not quiet, writes one line per
// figure with the time it took. Throws std::runtime_error naming the figure on a failure.
void drawFigures(const SceneSpec& scene, const DrawOptions& options, std::ostream& report);

// Draws the frame sequence of every run of `scene` (see renderFrameSequence).
void drawFrameSequences(const SceneSpec& scene, const DrawOptions& options, std::ostream& report);

// Draws the movie of every run of `scene` (see renderMovie).
void drawMovies(const SceneSpec& scene, const DrawOptions& options, std::ostream& report);

}  // namespace fracviz
