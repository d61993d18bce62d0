#pragma once
// run.h5, the HDF5 record of one run (layout: docs/output-format.md). Per frame, appended to
// chunked, deflate-compressed datasets extendible along the frame axis, so a long run streams to
// disk: /frames/time, position, velocity, omega, force, torque, kinetic energies. Once: /particles,
// /walls, and at the end the collision log /collisions (a compound table with the columns of
// collisions.csv). Root attributes: the resolved scene JSON, the program version, units, and
// `complete` / `time_reached`, which say how far the run got. The file is written as
// run.h5.partial, flushed every `flushEvery` frames, and renamed by close(). HDF5 stays in the
// implementation: this header needs no HDF5. HDF5's automatic error printing is turned off; its
// messages become the exceptions' text.
#include "engine/StateArchive.hpp"
#include "engine/Simulation.hpp"
#include "results/ParticleLoads.hpp"
#include "scene/Scene.hpp"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>

namespace fracviz {

class Hdf5RunWriter {
 public:
  // Creates `file`.partial with everything known before the first frame (complete = 0).
  // Throws std::runtime_error naming the file and HDF5's reason.
  Hdf5RunWriter(const std::filesystem::path& file, const RunSpec& run, const Simulation& world, const std::string& version);
  // Continues the run.h5 of a checkpoint (`resume`: what save() wrote): reopened, its frame
  // datasets cut back to the checkpoint's frames, /collisions (of a stopped run) removed until
  // close() writes it again. Throws std::runtime_error naming the file and HDF5's reason.
  Hdf5RunWriter(const std::filesystem::path& file, const RunSpec& run, StateReader& resume);
  Hdf5RunWriter(const Hdf5RunWriter&) = delete;
  Hdf5RunWriter& operator=(const Hdf5RunWriter&) = delete;
  // Without close(): the file is closed and the .partial removed.
  ~Hdf5RunWriter();

  // The world's committed state as the next frame.
  void writeFrame(const Simulation& world, const ParticleLoads& loads);

  // After world.finish(): writes /collisions from world.log(), `complete` and `time_reached`
  // (world.time()), closes the file and renames it. Throws std::runtime_error.
  void close(const Simulation& world, bool complete);

  std::size_t frames() const;

  // For a checkpoint: flushes the file to disk and saves the number of frames.
  void save(StateWriter& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fracviz
