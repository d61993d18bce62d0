#pragma once
// run.h5, the HDF5 record of one run (layout: docs/output-format.md). Per frame, appended to
// chunked, deflate-compressed datasets extendible along the frame axis, so a long run streams to
// disk: /frames/time, position, velocity, omega, force, torque, kinetic energies, contact_count;
// and the frame's collisions in progress appended to /frames/contacts/*, datasets extendible along
// a contact axis (frame k's rows follow the contact_count of the frames before it). Once: /particles,
// /walls, and at the end the collision log /collisions (a compound table with the columns of
// collisions.csv). Root attributes: the resolved scene JSON, the program version, units, and
// `complete` / `time_reached`, which say how far the run got. The file is written as
// run.h5.partial, flushed every `flushEvery` frames, and renamed by close(). HDF5 stays in the
// implementation: this header needs no HDF5. HDF5's automatic error printing is turned off; its
// messages become the exceptions' text.
//
// Pieces. HDF5 does not keep a file readable if the process dies while writing it (a chunk index
// half written, a chunk's space given to another), so no file a checkpoint needs is written after
// it: save() closes the file being written and the frames after it go to a new piece,
// run.h5.<first frame>.partial, which holds only /frames. close() then builds run.h5 from a copy
// of run.h5.partial (its frames up to the first piece) and the pieces' frames (each up to the
// next; a frame larger than a chunk is copied as its compressed chunks) with the contacts of those
// frames (their contact_count summed), and removes them. A restart takes the pieces that start before the checkpoint's frame
// count, reads them without writing, removes the later ones and starts a new piece.
//
// The collision table. A streamed log (results/CollisionStream) hands each row to appendCollision(),
// which spills it to run.h5.collisions.partial, a flat file of the table's rows: the HDF5 file a
// row would go to may be closed by the next checkpoint, and a flat file is cut back to a
// checkpoint's row count by a restart. close() builds /collisions from it (then removes it), as
// it built it from the whole log in memory, so the table is the same.
#include "engine/core/StateArchive.hpp"
#include "engine/simulation/Simulation.hpp"
#include "results/ParticleLoads.hpp"
#include "scene/Scene.hpp"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace fracviz {

class Hdf5RunWriter {
 public:
  // Creates `file`.partial with everything known before the first frame (complete = 0). `scene`:
  // the run's resolved scene as JSON text (run.resolved.dump(), made by the caller, which may have
  // let the document's particles go by then). Throws std::runtime_error naming the file and HDF5's reason.
  Hdf5RunWriter(const std::filesystem::path& file, const RunSpec& run, const Simulation& world, const std::string& version,
                const std::string& scene);
  // Continues the run.h5 of a checkpoint (`resume`: what save() wrote): run.h5.partial and the
  // pieces the checkpoint needs (or the run.h5 of a stopped run, renamed run.h5.partial) must hold
  // its frames; they are read, never written, and the frames after the checkpoint go to a new
  // piece. Throws std::runtime_error naming the file and what is missing or HDF5's reason.
  Hdf5RunWriter(const std::filesystem::path& file, const RunSpec& run, StateReader& resume);
  Hdf5RunWriter(const Hdf5RunWriter&) = delete;
  Hdf5RunWriter& operator=(const Hdf5RunWriter&) = delete;
  // Without close(): the file being written is closed and removed, unless a checkpoint needs it
  // (run.h5.partial once a piece was begun, and the pieces before the one being written), which
  // discard() says none does.
  ~Hdf5RunWriter();

  // After a failure that no checkpoint of this run can restart: without close(), destruction
  // removes every file this wrote.
  void discard() { discarded_ = true; }

  // The world's committed state as the next frame; `contacts` are its collisions in progress
  // (world.contacts(), as the VTK frame of the same state is given them).
  void writeFrame(const Simulation& world, const ParticleLoads& loads, const std::vector<ContactView>& contacts);

  // A row of /collisions, in order of id.
  void appendCollision(const CollisionRecord& record);

  // After world.finish(): writes /collisions (the rows appended, then world.log()'s), `complete`
  // and `time_reached` (world.time()), closes the file and renames it. Throws std::runtime_error.
  void close(const Simulation& world, bool complete);

  std::size_t frames() const;

  // For a checkpoint: closes the file being written, begins the next piece, saves the number of
  // frames; puts the rows appended on disk and saves their number.
  void save(StateWriter& out);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool discarded_ = false;
};

}  // namespace fracviz
