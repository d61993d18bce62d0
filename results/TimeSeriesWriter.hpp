#pragma once
// timeseries.csv (docs/scenes.md): `time,pair,overlap,normal_velocity,normal_force,in_collision`.
// A frame is written at the Start commit, every `every`-th Step commit and every Event commit
// (collision begins and ends); it has one row per traced pair (in contact or not) and one per
// collision in progress that is not traced.
#include "engine/World.hpp"
#include "results/AtomicFile.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace fracviz {

class TimeSeriesWriter {
 public:
  // `trace`: pairs of sphere ids (validated by the scene loader). Writes the header.
  TimeSeriesWriter(const std::filesystem::path& file, const World& world,
                   const std::vector<std::pair<int, int>>& trace, int every);

  // The World observer. World never reports its Start: call observe(world, CommitKind::Start) once
  // before advancing.
  void observe(const World& world, CommitKind kind);

  // Complete the file (rename from .partial).
  void commit() { file_.commit(); }

 private:
  struct Traced {
    int i, j;  // sphere indices
    std::string label;
  };
  void writeFrame(const World& world);
  void writeRow(double t, const std::string& label, double overlap, double velocity, double force, bool inCollision);

  AtomicFile file_;
  std::vector<Traced> trace_;
  int every_;
  long long steps_ = 0;
  std::string line_;
};

}  // namespace fracviz
