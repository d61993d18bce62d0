#pragma once
// A run's VTK frames as a movie at uniform simulated time (docs/output-format.md, "movie.ogv"):
// `<variant>/movie.ogv`, Ogg Theora through VTK's vtkOggTheoraWriter, each picture drawn as
// FrameScene draws a frame, with its time. Event frames (a collision's begin and end) crowd
// around collisions, so the movie does not play every frame: it samples the run at evenly
// spaced times and shows, at each, the frame nearest to it.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <vector>

namespace fracviz::render {

struct MovieOptions {
  int width = 1280, height = 720;  // pixels
  // Pictures in the movie; 0: one per frame, at most defaultMovieFrames.
  std::size_t pictures = 0;
  int rate = 25;  // pictures per second of movie
  // Called after every picture, with the number drawn so far and the number in the movie.
  std::function<void(std::size_t done, std::size_t total)> progress;
};

inline constexpr std::size_t defaultMovieFrames = 200;

// The frames shown at `count` evenly spaced times from the first frame's time to the last's
// (`times` in frame order, non-decreasing): for each, the index of the frame nearest in time, the
// earlier of two equally near. Empty if `times` is; `count` 1 gives the first frame.
std::vector<std::size_t> uniformTimeFrames(const std::vector<double>& times, std::size_t count);

// Writes `<variantDirectory>/movie.ogv` (under a temporary name, renamed when complete; never
// through a link) and returns the number of pictures in it. Throws std::runtime_error as
// FrameScene's constructor does, or naming the file when the movie cannot be written.
std::size_t renderMovie(const std::filesystem::path& variantDirectory, const MovieOptions& options);

}  // namespace fracviz::render
