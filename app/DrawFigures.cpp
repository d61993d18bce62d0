#include "app/DrawFigures.hpp"

#include "app/ProgressBar.hpp"
#include "render/FigureRequest.hpp"
#include "render/Figures.hpp"
#include "render/FrameMovie.hpp"
#include "render/FrameSequence.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <system_error>

namespace fracviz {

namespace {

std::string elapsedSince(std::chrono::steady_clock::time_point start) {
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  char text[32];
  std::snprintf(text, sizeof text, "%.2f s", s);
  return text;
}

}  // namespace

void drawFigures(const SceneSpec& scene, const DrawOptions& options, std::ostream& report) {
  if (scene.figures.empty()) return;
  const auto figuresDir = options.outputDir / "figures";
  for (const FigureSpec& figure : scene.figures) {
    render::FigureRequest request;
    request.name = figure.name;
    request.labels = figure.labels;
    request.particle = figure.particle;
    request.width = figure.width;
    request.height = figure.height;
    request.png = figuresDir / (figure.name + ".png");
    request.csv = figuresDir / (figure.name + ".csv");
    if (scene.column) request.studyDirectory = options.outputDir;
    std::string missing;
    for (const std::string& name : figure.variants) {
      const auto run = std::find_if(scene.runs.begin(), scene.runs.end(), [&](const RunSpec& r) { return r.name == name; });
      std::error_code ec;
      if (run == scene.runs.end()) {
        missing = name + " was not run";
        break;
      }
      if (!std::filesystem::is_directory(options.outputDir / name, ec)) {  // --draw-only on a partial set
        missing = name + " has no results in " + options.outputDir.string();
        break;
      }
      request.variants.push_back({name, options.outputDir / name, run->resolved});
    }
    if (!missing.empty()) {
      if (!options.quiet) report << figure.name << ": not drawn, variant " << missing << std::endl;
      continue;
    }
    const auto start = std::chrono::steady_clock::now();
    try {
      std::filesystem::create_directories(figuresDir);
      render::drawFigure(request);
    } catch (const std::exception& e) {
      throw std::runtime_error("figure " + figure.name + ": " + e.what());
    }
    if (!options.quiet)
      report << "figures/" << figure.name << ".png drawn in " << elapsedSince(start) << std::endl;
  }
}

namespace {

// Draws something of every run of `scene` with one progress bar: `draw(variantDirectory, progress)`
// returns the line to report after "<variant>/"; a failure is rethrown naming `what` and the variant.
template <class Draw>
void drawEachVariant(const SceneSpec& scene, const DrawOptions& options, std::ostream& report, const std::string& what,
                     Draw draw) {
  ProgressBar bar(ProgressBar::wanted(options.quiet));
  for (const RunSpec& run : scene.runs) {
    const auto start = std::chrono::steady_clock::now();
    const auto progress = [&](std::size_t done, std::size_t total) {
      bar.update(total ? static_cast<double>(done) / static_cast<double>(total) : 1.0, what + " of " + run.name, std::nan(""));
    };
    std::string line;
    try {
      line = draw(options.outputDir / run.name, progress);
    } catch (const std::exception& e) {
      bar.clear();
      throw std::runtime_error(what + " of variant " + run.name + ": " + e.what());
    }
    bar.clear();
    if (!options.quiet) report << run.name << "/" << line << " drawn in " << elapsedSince(start) << std::endl;
  }
}

}  // namespace

void drawFrameSequences(const SceneSpec& scene, const DrawOptions& options, std::ostream& report) {
  drawEachVariant(scene, options, report, "frames", [&](const std::filesystem::path& dir, const auto& progress) {
    render::FrameSequenceOptions frames;
    frames.width = options.frameWidth;
    frames.height = options.frameHeight;
    frames.progress = progress;
    return "frames: " + std::to_string(render::renderFrameSequence(dir, frames)) + " PNG frames";
  });
}

void drawMovies(const SceneSpec& scene, const DrawOptions& options, std::ostream& report) {
  drawEachVariant(scene, options, report, "movie", [&](const std::filesystem::path& dir, const auto& progress) {
    render::MovieOptions movie;
    movie.width = options.frameWidth;
    movie.height = options.frameHeight;
    movie.pictures = options.moviePictures;
    movie.progress = progress;
    const std::size_t pictures = render::renderMovie(dir, movie);
    return "movie.ogv: " + std::to_string(pictures) + " pictures at " + std::to_string(movie.rate) + " per second";
  });
}

}  // namespace fracviz
