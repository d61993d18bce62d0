#pragma once
// A file that appears complete or not at all: written as `<name>.partial` in the same directory and
// renamed to `<name>` by commit(). Destroyed without commit() (an error, an exception), the
// temporary file is removed (unless keep()) and an existing `<name>` is left untouched. The
// temporary file is created and continued as results/OwnFile.hpp says: never through a link.
#include "results/OwnFile.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <ostream>

namespace fracviz {

// The same rule for files that a library writes by name (VTK, HDF5): write to temporaryPath(target),
// then commitTemporary() renames it to `target` (throws std::runtime_error naming both; refuses a
// link or anything but a regular file at `target`). commitFile() does the same from another
// temporary name (run.h5 built beside its pieces).
std::filesystem::path temporaryPath(const std::filesystem::path& target);
void commitTemporary(const std::filesystem::path& target);
void commitFile(const std::filesystem::path& temporary, const std::filesystem::path& target);

// A restart continues a file written before (app/Checkpointing): `<name>.partial` if it is still
// there (the run was killed), else `<name>` (the run was stopped and completed its files), which
// becomes `<name>.partial` again until it is complete once more. Returns the temporary path.
// Throws std::runtime_error if neither exists.
std::filesystem::path reopenTemporary(const std::filesystem::path& target);

class AtomicFile {
 public:
  // Throws std::runtime_error if the temporary file cannot be created.
  explicit AtomicFile(std::filesystem::path target);
  // Continues the file (reopenTemporary) from its first `size` bytes, cutting off what came after.
  // Throws std::runtime_error if it is shorter.
  AtomicFile(std::filesystem::path target, std::uintmax_t size);
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  ~AtomicFile();

  std::ostream& stream() { return file_->out(); }
  const std::filesystem::path& target() const { return target_; }

  // Writes out what is buffered and returns the file's length (for a checkpoint). Throws
  // std::runtime_error if a write failed.
  std::uintmax_t flushedSize();

  // Flush, close and rename. Throws std::runtime_error if any write failed.
  void commit();

  // The temporary file stays when this is destroyed without commit(): a checkpoint needs it.
  void keep() { kept_ = true; }

 private:
  std::filesystem::path target_, temporary_;
  std::unique_ptr<DescriptorStream> file_;
  bool committed_ = false, kept_ = false;
};

}  // namespace fracviz
