#include "results/AtomicFile.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace fracviz {

namespace {
std::string reason() { return errno != 0 ? std::string(": ") + std::strerror(errno) : std::string(); }
}  // namespace

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)), temporary_(target_.string() + ".partial") {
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
  std::error_code ec;
  std::filesystem::rename(temporary_, target_, ec);
  if (ec) throw std::runtime_error("cannot rename " + temporary_.string() + " to " + target_.string() + ": " + ec.message());
  committed_ = true;
}

}  // namespace fracviz
