#include "results/CollisionStream.hpp"

#include "results/CollisionLogWriter.hpp"
#include "results/Hdf5RunWriter.hpp"

namespace fracviz {

namespace {
constexpr std::uint32_t streamTag = 0x434F4C53;  // "COLS"
constexpr std::size_t chunkBytes = 1 << 20;      // rows gathered before they are written
}  // namespace

CollisionStream::CollisionStream(const std::filesystem::path& file, Hdf5RunWriter* hdf5, bool listed)
    : hdf5_(hdf5), tally_(listed) {
  csv_.emplace(file);
  csv_->stream() << collisionLogHeader;
}

CollisionStream::CollisionStream(const std::filesystem::path& file, Hdf5RunWriter* hdf5, bool listed,
                                 StateReader& resume)
    : hdf5_(hdf5), tally_(listed) {
  resume.expectTag(streamTag, "the collision log's position");
  rows_ = static_cast<std::size_t>(resume.getCount());
  const std::uintmax_t bytes = resume.getCount();
  tally_.restore(resume);
  csv_.emplace(file, bytes);
}

void CollisionStream::ended(const CollisionRecord& record) {
  row(record);
  if (hdf5_) hdf5_->appendCollision(record);
}

void CollisionStream::row(const CollisionRecord& record) {
  appendCollisionRow(chunk_, record);
  tally_.add(record);
  ++rows_;
  ++bufferedRows_;
  if (chunk_.size() >= chunkBytes) writeChunk();
}

void CollisionStream::writeChunk() {
  csv_->stream() << chunk_;
  chunk_.clear();
  bufferedRows_ = 0;
}

void CollisionStream::save(StateWriter& out) {
  writeChunk();
  out.putTag(streamTag);
  out.putCount(rows_);
  out.putCount(csv_->flushedSize());
  tally_.save(out);
}

void CollisionStream::close(const Simulation& world) {
  for (const CollisionRecord& r : world.log()) row(r);  // Hdf5RunWriter::close takes them itself
  writeChunk();
  csv_->commit();
}

}  // namespace fracviz
