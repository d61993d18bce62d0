#include "results/AtomicFile.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace fracviz {

namespace {
std::string reason() { return errno != 0 ? std::string(": ") + std::strerror(errno) : std::string(); }
}  // namespace

std::filesystem::path temporaryPath(const std::filesystem::path& target) { return target.string() + ".partial"; }

void commitTemporary(const std::filesystem::path& target) {
  const std::filesystem::path temporary = temporaryPath(target);
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) throw std::runtime_error("cannot rename " + temporary.string() + " to " + target.string() + ": " + ec.message());
}

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)), temporary_(temporaryPath(target_)) {
  errno = 0;
  out_.open(temporary_, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot create " + temporary_.string() + reason());
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  out_.close();
  std::error_code ignored;
  std::filesystem::remove(temporary_, ignored);
}

void AtomicFile::commit() {
  if (committed_) return;
  errno = 0;
  out_.flush();
  out_.close();
  if (!out_) throw std::runtime_error("cannot write " + temporary_.string() + reason());
  commitTemporary(target_);
  committed_ = true;
}

}  // namespace fracviz
