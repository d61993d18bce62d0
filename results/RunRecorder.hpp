#pragma once
// Everything a run writes as it goes, under the variant's folder: timeseries.csv, the VTK
// frames (frames/, if output.vtk) and run.h5 (if output.hdf5), all at the frames of one
// FrameSchedule (so frame k is the same state in every file); and collisions.csv with run.h5's
// /collisions and summary.json's collisions, from the log streamed to collisions().
//
// Use: construct before the first step, world.streamCollisions(&collisions()), observe(world,
// Start), pass every commit to observe(), then after the last step writeFinalFrame(),
// world.finish(), close(). A run that failed calls
// abandon() instead: the VTK collections and run.h5 are closed as incomplete, timeseries.csv is
// dropped (as before), and nothing is left under a .partial name; unless a checkpoint of the run
// is on disk, which needs the .partial files to restart: then they stay as they are.
#include "engine/simulation/Simulation.hpp"
#include "results/CollisionStream.hpp"
#include "results/FrameSchedule.hpp"
#include "results/Hdf5RunWriter.hpp"
#include "results/ParticleLoads.hpp"
#include "results/ParticleSeriesWriter.hpp"
#include "results/TimeSeriesWriter.hpp"
#include "results/VtkFrameWriter.hpp"
#include "scene/Scene.hpp"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace fracviz {

class RunRecorder {
 public:
  // `dir` exists. `scene`: the resolved scene as JSON text, for run.h5 (Hdf5RunWriter). Throws
  // std::runtime_error if a file cannot be created.
  RunRecorder(const std::filesystem::path& dir, const RunSpec& run, const Simulation& world, const std::string& version,
              const std::string& scene);
  // Continues the files of a checkpoint (`resume`: what save() wrote, `world` restored from the
  // same checkpoint): each is cut back to where it stood, and the run goes on from the next commit.
  RunRecorder(const std::filesystem::path& dir, const RunSpec& run, const Simulation& world, StateReader& resume);

  // For a checkpoint, after the commit just observed: puts every file's content on disk and saves
  // where each stands and where the frame schedule is.
  void save(StateWriter& out);

  // Every commit, in order, starting with CommitKind::Start before the first step.
  void observe(const Simulation& world, CommitKind kind);

  // After the last step and before world.finish(): the final state becomes a frame unless it is one.
  void writeFinalFrame(const Simulation& world);

  // After world.finish(): complete every file. `complete` is false when the run was stopped early.
  void close(const Simulation& world, bool complete);

  // After a failure: close what can be, as incomplete, and swallow further errors. With
  // `keepForCheckpoint`, every .partial file a checkpoint of this run needs is kept instead.
  void abandon(const Simulation& world, bool keepForCheckpoint) noexcept;

  std::size_t frames() const { return frames_; }
  // The sink for the world's collision log (Simulation::streamCollisions).
  CollisionStream& collisions() { return *collisions_; }
  const CollisionStream& collisions() const { return *collisions_; }

 private:
  void writeFrame(const Simulation& world);

  FrameSchedule schedule_;
  ParticleLoads loads_;
  std::optional<TimeSeriesWriter> series_;  // always there once constructed
  std::unique_ptr<ParticleSeriesWriter> particles_;
  std::unique_ptr<VtkFrameWriter> vtk_;
  std::unique_ptr<Hdf5RunWriter> hdf5_;
  std::optional<CollisionStream> collisions_;  // always there once constructed
  std::size_t frames_ = 0;
};

}  // namespace fracviz
