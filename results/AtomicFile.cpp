#include "results/AtomicFile.hpp"

#include <stdexcept>
#include <system_error>

namespace fracviz {

std::filesystem::path temporaryPath(const std::filesystem::path& target) { return target.string() + ".partial"; }

void commitTemporary(const std::filesystem::path& target) { commitFile(temporaryPath(target), target); }

void commitFile(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  expectFileOrNothing(target);
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) throw std::runtime_error("cannot rename " + temporary.string() + " to " + target.string() + ": " + ec.message());
}

AtomicFile::AtomicFile(std::filesystem::path target)
    : target_(std::move(target)), temporary_(temporaryPath(target_)),
      file_(std::make_unique<DescriptorStream>(createOwnFile(temporary_), std::ios::out)) {}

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
    : target_(std::move(target)), temporary_(reopenTemporary(target_)),
      file_(std::make_unique<DescriptorStream>(continueOwnFile(temporary_, size), std::ios::out)) {}

std::uintmax_t AtomicFile::flushedSize() {
  const bool written = file_->flush();
  const auto position = file_->out().tellp();
  if (!written || position < 0) throw std::runtime_error("cannot write " + temporary_.string() + file_->reason());
  return static_cast<std::uintmax_t>(position);
}

AtomicFile::~AtomicFile() {
  if (committed_) return;
  file_->close();
  if (kept_) return;
  removeOwnFile(temporary_);
}

void AtomicFile::commit() {
  if (committed_) return;
  if (!file_->close()) throw std::runtime_error("cannot write " + temporary_.string() + file_->reason());
  commitTemporary(target_);
  committed_ = true;
}

}  // namespace fracviz
