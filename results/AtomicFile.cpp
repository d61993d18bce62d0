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

std::filesystem::path reopenTemporary(const std::filesystem::path& target) {
  const std::filesystem::path temporary = temporaryPath(target);
  std::error_code ec;
  // A restart cuts the file back: only a regular file, never what a link points to.
  for (const std::filesystem::path& file : {temporary, target})
    if (std::filesystem::is_symlink(std::filesystem::symlink_status(file, ec)))
      throw std::runtime_error("cannot continue " + target.string() + ": " + file.filename().string() +
                               " is a symbolic link, not a file fracviz wrote");
  if (std::filesystem::exists(temporary, ec)) return temporary;
  if (!std::filesystem::exists(target, ec))
    throw std::runtime_error("cannot continue " + target.string() + ": neither it nor " + temporary.filename().string() +
                             " is there any more");
  std::filesystem::rename(target, temporary, ec);
  if (ec) throw std::runtime_error("cannot rename " + target.string() + " to " + temporary.string() + ": " + ec.message());
  return temporary;
}

AtomicFile::AtomicFile(std::filesystem::path target, std::uintmax_t size)
    : target_(std::move(target)), temporary_(reopenTemporary(target_)) {
  std::error_code ec;
  const std::uintmax_t length = std::filesystem::file_size(temporary_, ec);
  if (ec) throw std::runtime_error("cannot continue " + temporary_.string() + ": " + ec.message());
  if (length < size)
    throw std::runtime_error("cannot continue " + temporary_.string() + ": it has " + std::to_string(length) +
                             " bytes, fewer than the " + std::to_string(size) + " it had at the checkpoint");
  std::filesystem::resize_file(temporary_, size, ec);
  if (ec) throw std::runtime_error("cannot cut " + temporary_.string() + " back to the checkpoint: " + ec.message());
  errno = 0;
  out_.open(temporary_, std::ios::binary | std::ios::in | std::ios::out);  // not app: tellp() must be the length
  out_.seekp(0, std::ios::end);
  if (!out_) throw std::runtime_error("cannot open " + temporary_.string() + reason());
}

std::uintmax_t AtomicFile::flushedSize() {
  errno = 0;
  out_.flush();
  const auto position = out_.tellp();
  if (!out_ || position < 0) throw std::runtime_error("cannot write " + temporary_.string() + reason());
  return static_cast<std::uintmax_t>(position);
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
