#pragma once
// timeseries.csv (docs/scenes.md): `time,pair,overlap,normal_velocity,normal_force,in_collision`.
// A frame (the caller decides which states are frames: RunRecorder, FrameSchedule) has one row per
// traced pair (in contact or not) and one per collision in progress that is not traced.
#include "engine/core/StateArchive.hpp"
#include "engine/simulation/Simulation.hpp"
#include "results/AtomicFile.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace fracviz {

class TimeSeriesWriter {
 public:
  // `trace`: pairs of sphere ids (validated by the scene loader). Writes the header.
  // With `resume` (what save() wrote at a checkpoint): continue the file from there, no header.
  TimeSeriesWriter(const std::filesystem::path& file, const Simulation& world,
                   const std::vector<std::pair<int, int>>& trace, StateReader* resume = nullptr);

  // The rows of the world's committed state.
  void writeFrame(const Simulation& world, const std::vector<ContactView>& contacts);

  // Complete the file (rename from .partial).
  void commit() { file_.commit(); }
  // Keep the .partial file if this is destroyed without commit(): a checkpoint needs it.
  void keep() { file_.keep(); }

  // For a checkpoint: puts everything written on disk and saves the file's length.
  void save(StateWriter& out) { out.putCount(file_.flushedSize()); }

 private:
  struct Traced {
    int i, j;  // sphere indices
    std::string label;
  };
  void writeRow(double t, const std::string& label, double overlap, double velocity, double force, bool inCollision);

  AtomicFile file_;
  std::vector<Traced> trace_;
  std::string line_;
};

}  // namespace fracviz
