#pragma once
// A run's collision log streamed to its outputs as the engine logs it (engine/contact/CollisionSink.hpp),
// so that a long run holds no log in memory: each record becomes a row of collisions.csv, written
// as collisions.csv.partial in chunks and renamed by close(); a row of run.h5's /collisions
// (Hdf5RunWriter::appendCollision); and a count or entry of summary.json (CollisionTally). The
// files are the ones a log held in memory and written at the end gives.
#include "engine/contact/CollisionSink.hpp"
#include "engine/simulation/Simulation.hpp"
#include "engine/core/StateArchive.hpp"
#include "results/AtomicFile.hpp"
#include "results/CollisionTally.hpp"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace fracviz {

class Hdf5RunWriter;

class CollisionStream final : public CollisionSink {
 public:
  // Creates `file`.partial with the header. `hdf5` (may be null) gets every row too; `listed`:
  // output.summaryCollisions. Throws std::runtime_error if the file cannot be created.
  CollisionStream(const std::filesystem::path& file, Hdf5RunWriter* hdf5, bool listed);
  // Continues from a checkpoint (`resume`: what save() wrote): the file is cut back to its length
  // then. `hdf5` continues its own rows (Hdf5RunWriter's restart).
  CollisionStream(const std::filesystem::path& file, Hdf5RunWriter* hdf5, bool listed, StateReader& resume);

  void ended(const CollisionRecord& record) override;

  // For a checkpoint: the rows on disk, their number and bytes, and the tally so far.
  void save(StateWriter& out);

  // After world.finish(): the records still in world.log() (none when the world streamed to this),
  // then the file is renamed. Throws std::runtime_error.
  void close(const Simulation& world);

  // Keep collisions.csv.partial if this is destroyed without close(): a checkpoint needs it.
  void keep() { csv_->keep(); }

  std::size_t rows() const { return rows_; }
  std::size_t bufferedRows() const { return bufferedRows_; }  // rows not yet written to the file
  const CollisionTally& tally() const { return tally_; }

 private:
  void row(const CollisionRecord& record);
  void writeChunk();

  std::optional<AtomicFile> csv_;
  Hdf5RunWriter* hdf5_;
  CollisionTally tally_;
  std::string chunk_;  // rows not yet written
  std::size_t rows_ = 0, bufferedRows_ = 0;
};

}  // namespace fracviz
