#pragma once
// How fracviz opens the files it writes, so that nothing found where one of them belongs (a
// symbolic link, a FIFO, a device, a directory) is ever followed, truncated or written through: a
// new file is created with O_EXCL | O_NOFOLLOW, a file continued by a restart is opened with
// O_NOFOLLOW, must be a regular file and is cut back through its descriptor, not its name.
// Every error is a std::runtime_error naming the file and the reason.
#include <ext/stdio_filebuf.h>

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <ostream>
#include <string>

namespace fracviz {

// Creates `file` for writing (mode 0666 less the umask, as std::ofstream) and returns its
// descriptor. A regular file already there is what a fracviz killed while writing it left (its
// name is removed and the file created anew, so nothing is written through it); anything else
// there is refused.
int createOwnFile(const std::filesystem::path& file);

// Opens `file`, which fracviz wrote before (a restart), for writing at its first `size` bytes: what
// came after is cut off. Refuses a link or anything but a regular file, and a file shorter than `size`.
int continueOwnFile(const std::filesystem::path& file, std::uintmax_t size);

// Opens `file` for reading, refusing a link or anything but a regular file.
int readOwnFile(const std::filesystem::path& file);

// For a library that creates `file` by name (HDF5, with its exclusive flag): as createOwnFile, a
// killed run's regular file is removed and anything else refused, so that the name is free.
void freeNameFor(const std::filesystem::path& file);

// Removes `file` if it is a regular file, as one fracviz wrote and no longer needs; a link or
// anything else found there is left alone (what it points to is never touched). Returns whether a
// file was removed; never throws, for use in cleanups.
bool removeOwnFile(const std::filesystem::path& file) noexcept;

// Refuses anything but a regular file or nothing at `file`, before a file is renamed to it.
void expectFileOrNothing(const std::filesystem::path& file);

// `from` copied to `to`, a new file (createOwnFile). Removes `to` and throws if a write fails.
void copyToOwnFile(const std::filesystem::path& from, const std::filesystem::path& to);

// A stream over a descriptor it owns and closes, which remembers why a write failed: a stream
// that has failed writes nothing more, so errno no longer says why when the failure is reported.
class DescriptorStream {
 public:
  DescriptorStream(int fd, std::ios::openmode mode);
  DescriptorStream(const DescriptorStream&) = delete;
  DescriptorStream& operator=(const DescriptorStream&) = delete;

  std::ostream& out() { return out_; }
  std::istream& in() { return in_; }
  // Flushes and closes; false if a write or the close failed (error() says why).
  bool close();
  // Flushes; false if a write failed.
  bool flush();
  // The errno of the first write that failed, else 0.
  int error() const { return buffer_.error; }
  // ": <the system's reason>" for that write, for a message naming the file; "" if none failed.
  std::string reason() const;

 private:
  struct Buffer : __gnu_cxx::stdio_filebuf<char> {
    using stdio_filebuf::stdio_filebuf;
    int error = 0;

   protected:
    std::streamsize xsputn(const char* s, std::streamsize n) override;
    int_type overflow(int_type c) override;
    int sync() override;
  };
  Buffer buffer_;
  std::ostream out_;
  std::istream in_;
};

}  // namespace fracviz
