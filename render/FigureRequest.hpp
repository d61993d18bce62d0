#pragma once
// What drawing one of the paper's figures needs: the runs it shows (their result directories and
// resolved scenes) and where the picture and the CSV of its numbers go (docs/figures.md).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace fracviz::render {

struct FigureVariant {
  std::string name;                 // the variant's name: the legend's label
  std::filesystem::path directory;  // DIR/<variant>/: timeseries.csv, particles.csv, collisions.csv, ...
  // The variant's resolved scene (its scene.json), the run's own: a large scene's document is tens
  // of MB, so a figure refers to it rather than holding a copy. It outlives the request.
  const nlohmann::json& resolved;

  // time.duration of its scene, s.
  double duration() const { return resolved.at("time").at("duration").get<double>(); }
};

struct FigureRequest {
  std::string name;                     // e.g. "fig6_trajectories"
  std::vector<FigureVariant> variants;  // in the order the scene lists them
  std::vector<std::string> labels;      // legend labels, one per variant; empty: the variant names
  int particle = 1;                     // fig7_velocities: the particle shown
  std::filesystem::path studyDirectory; // a column study's DIR (energy_lost.csv); empty otherwise
  std::filesystem::path png;            // DIR/figures/<name>.png
  std::filesystem::path csv;            // DIR/figures/<name>.csv: the numbers the picture shows
  int width = 1600, height = 1000;      // pixels

  // Variant `v`'s legend label.
  const std::string& label(std::size_t v) const { return labels.empty() ? variants[v].name : labels[v]; }
  // The longest of its variants' runs, s: where a time axis ends.
  double longestRun() const {
    double end = 0;
    for (const FigureVariant& v : variants) end = std::max(end, v.duration());
    return end;
  }
};

}  // namespace fracviz::render
