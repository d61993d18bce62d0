#pragma once
// The engine's dynamic state as a flat sequence of typed values, for checkpoints: World::save
// writes, World::restore reads back in the same order. Values are stored as their native bytes, so
// a double comes back bit for bit (a restart continues bit-identically on the same build). The
// engine knows nothing of files: results/CheckpointFile stores the bytes.
// Written here, not with a serialisation library: a dozen typed puts, read back in order with a
// bounds check, is all it needs, and it keeps the engine on Eigen + GSL alone.
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace fracviz {

// A checkpoint that does not fit what reads it: truncated, from another engine version, or for
// another scene. The message says which value did not fit.
class StateArchiveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StateWriter {
 public:
  void putDouble(double v) { raw(&v, sizeof v); }
  void putInt(std::int64_t v) { raw(&v, sizeof v); }
  void putBool(bool v) { putInt(v ? 1 : 0); }
  void putSize(std::size_t v) { putInt(static_cast<std::int64_t>(v)); }  // a length of what follows
  void putCount(std::uintmax_t v) { putInt(static_cast<std::int64_t>(v)); }  // a counter, a file length
  void putVector(const Eigen::Vector3d& v) { raw(v.data(), sizeof(double) * 3); }
  void putMatrix(const Eigen::Matrix3Xd& m);  // columns, then the values
  void putDoubles(const std::vector<double>& v);
  void putText(const std::string& s);
  // A marker that the reader checks: a misaligned or foreign archive fails there, not later.
  void putTag(std::uint32_t tag) { putInt(tag); }

  const std::vector<unsigned char>& bytes() const { return bytes_; }

 private:
  void raw(const void* data, std::size_t size);
  std::vector<unsigned char> bytes_;
};

class StateReader {
 public:
  StateReader(const unsigned char* data, std::size_t size) : data_(data), size_(size) {}
  explicit StateReader(const std::vector<unsigned char>& bytes) : StateReader(bytes.data(), bytes.size()) {}

  double getDouble();
  std::int64_t getInt();
  // An int in [low, high]: throws StateArchiveError "the engine state holds <what> <value>" otherwise.
  int getInt(std::int64_t low, std::int64_t high, const char* what);
  bool getBool();
  std::size_t getSize();       // a length of what follows: throws if negative or beyond the bytes left
  std::uintmax_t getCount();   // a counter: throws if negative
  // An index into a table of `bound` entries (a slot, a body): throws StateArchiveError naming
  // `what` unless 0 <= index < bound. Not getSize(): an index says nothing of the bytes left.
  std::size_t getIndex(std::size_t bound, const char* what);
  Eigen::Vector3d getVector();
  Eigen::Matrix3Xd getMatrix();
  std::vector<double> getDoubles();
  std::string getText();
  // Throws StateArchiveError naming `what` unless the next value is `tag`.
  void expectTag(std::uint32_t tag, const char* what);
  // Throws unless every byte was read.
  void expectEnd() const;

 private:
  void raw(void* data, std::size_t size);
  const unsigned char* data_;
  std::size_t size_, offset_ = 0;
};

}  // namespace fracviz
