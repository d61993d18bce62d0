#include "engine/core/StateArchive.hpp"

#include <cstring>

namespace fracviz {

void StateWriter::raw(const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  bytes_.insert(bytes_.end(), p, p + size);
}

void StateWriter::putMatrix(const Eigen::Matrix3Xd& m) {
  putSize(static_cast<std::size_t>(m.cols()));
  raw(m.data(), sizeof(double) * static_cast<std::size_t>(m.size()));
}

void StateWriter::putDoubles(const std::vector<double>& v) {
  putSize(v.size());
  raw(v.data(), sizeof(double) * v.size());
}

void StateWriter::putText(const std::string& s) {
  putSize(s.size());
  raw(s.data(), s.size());
}

void StateReader::raw(void* data, std::size_t size) {
  if (size > size_ - offset_)
    throw StateArchiveError("the engine state ends early (" + std::to_string(size_) + " bytes, " +
                            std::to_string(size) + " more wanted at byte " + std::to_string(offset_) + ")");
  if (size > 0) std::memcpy(data, data_ + offset_, size);
  offset_ += size;
}

double StateReader::getDouble() {
  double v = 0;
  raw(&v, sizeof v);
  return v;
}

std::int64_t StateReader::getInt() {
  std::int64_t v = 0;
  raw(&v, sizeof v);
  return v;
}

int StateReader::getInt(std::int64_t low, std::int64_t high, const char* what) {
  const std::int64_t v = getInt();
  if (v < low || v > high) throw StateArchiveError(std::string("the engine state holds ") + what + " " + std::to_string(v));
  return static_cast<int>(v);
}

bool StateReader::getBool() { return getInt() != 0; }

std::size_t StateReader::getSize() {
  const std::int64_t v = getInt();
  // No count can exceed the bytes left: this also stops a corrupt count from allocating.
  if (v < 0 || static_cast<std::uint64_t>(v) > size_ - offset_)
    throw StateArchiveError("the engine state holds a count of " + std::to_string(v) + " at byte " +
                            std::to_string(offset_) + ", more than the bytes left");
  return static_cast<std::size_t>(v);
}

std::uintmax_t StateReader::getCount() {
  const std::int64_t v = getInt();
  if (v < 0) throw StateArchiveError("the engine state holds a negative count at byte " + std::to_string(offset_ - 8));
  return static_cast<std::uintmax_t>(v);
}

std::size_t StateReader::getIndex(std::size_t bound, const char* what) {
  const std::int64_t v = getInt();
  if (v < 0 || static_cast<std::uint64_t>(v) >= bound)
    throw StateArchiveError(std::string("the engine state holds ") + what + " " + std::to_string(v) + " at byte " +
                            std::to_string(offset_ - sizeof(std::int64_t)) + ", outside the " + std::to_string(bound) +
                            " entries it indexes");
  return static_cast<std::size_t>(v);
}

Eigen::Vector3d StateReader::getVector() {
  Eigen::Vector3d v;
  raw(v.data(), sizeof(double) * 3);
  return v;
}

Eigen::Matrix3Xd StateReader::getMatrix() {
  const std::size_t cols = getSize();
  Eigen::Matrix3Xd m(3, static_cast<Eigen::Index>(cols));
  raw(m.data(), sizeof(double) * 3 * cols);
  return m;
}

std::vector<double> StateReader::getDoubles() {
  std::vector<double> v(getSize());
  raw(v.data(), sizeof(double) * v.size());
  return v;
}

std::string StateReader::getText() {
  std::string s(getSize(), '\0');
  raw(s.data(), s.size());
  return s;
}

void StateReader::expectTag(std::uint32_t tag, const char* what) {
  const std::int64_t found = getInt();
  if (found != static_cast<std::int64_t>(tag))
    throw StateArchiveError(std::string("the engine state does not fit this scene or build: expected ") + what +
                            " at byte " + std::to_string(offset_ - sizeof(std::int64_t)));
}

void StateReader::expectEnd() const {
  if (offset_ != size_)
    throw StateArchiveError("the engine state has " + std::to_string(size_ - offset_) + " bytes left over");
}

}  // namespace fracviz
