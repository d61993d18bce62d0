#include "results/OwnFile.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fracviz {

namespace {

std::string reasonOf(int error) { return std::strerror(error); }

// What is at `file` when it is not a regular file, in the words of the refusal.
const char* kindOf(mode_t mode) {
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

[[noreturn]] void refuseKind(const std::filesystem::path& file, mode_t mode) {
  throw std::runtime_error("cannot write " + file.string() + ": it is " + kindOf(mode) +
                           ", not a file fracviz wrote (fracviz follows no link and writes regular files only)");
}

// lstat: false if nothing is there; throws on another error.
bool lookAt(const std::filesystem::path& file, struct stat& st) {
  if (::lstat(file.c_str(), &st) == 0) return true;
  if (errno == ENOENT) return false;
  throw std::runtime_error("cannot write " + file.string() + ": " + reasonOf(errno));
}

void removeLeftover(const std::filesystem::path& file) {
  struct stat st {};
  if (!lookAt(file, st)) return;
  if (!S_ISREG(st.st_mode)) refuseKind(file, st.st_mode);
  if (::unlink(file.c_str()) != 0 && errno != ENOENT)
    throw std::runtime_error("cannot remove " + file.string() + ", left by an earlier run: " + reasonOf(errno));
}

// O_NONBLOCK: opening a FIFO for writing must not wait for a reader (it is refused after fstat).
int openRegular(const std::filesystem::path& file, int flags, const char* verb) {
  const int fd = ::open(file.c_str(), flags | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    const int error = errno;
    struct stat st {};
    if ((error == ELOOP || error == ENXIO || error == EISDIR) && lookAt(file, st)) refuseKind(file, st.st_mode);
    throw std::runtime_error(std::string(verb) + " " + file.string() + ": " + reasonOf(error));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    refuseKind(file, st.st_mode);
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  return fd;
}

}  // namespace

int createOwnFile(const std::filesystem::path& file) {
  for (int attempt = 0;; ++attempt) {
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    const int error = errno;
    if (error != EEXIST || attempt > 0) {
      struct stat st {};
      if (error == EEXIST && lookAt(file, st) && !S_ISREG(st.st_mode)) refuseKind(file, st.st_mode);
      throw std::runtime_error("cannot create " + file.string() + ": " + reasonOf(error));
    }
    removeLeftover(file);
  }
}

int continueOwnFile(const std::filesystem::path& file, std::uintmax_t size) {
  const int fd = openRegular(file, O_WRONLY, "cannot continue");
  struct stat st {};
  std::string problem;
  if (::fstat(fd, &st) != 0)
    problem = reasonOf(errno);
  else if (static_cast<std::uintmax_t>(st.st_size) < size)
    problem = "it has " + std::to_string(st.st_size) + " bytes, fewer than the " + std::to_string(size) +
              " it had at the checkpoint";
  else if (::ftruncate(fd, static_cast<off_t>(size)) != 0 || ::lseek(fd, 0, SEEK_END) < 0)
    problem = "cannot cut it back to the checkpoint: " + reasonOf(errno);
  if (!problem.empty()) {
    ::close(fd);
    throw std::runtime_error("cannot continue " + file.string() + ": " + problem);
  }
  return fd;
}

int readOwnFile(const std::filesystem::path& file) { return openRegular(file, O_RDONLY, "cannot read"); }

void freeNameFor(const std::filesystem::path& file) { removeLeftover(file); }

bool removeOwnFile(const std::filesystem::path& file) noexcept {
  struct stat st {};
  return ::lstat(file.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::unlink(file.c_str()) == 0;
}

void expectFileOrNothing(const std::filesystem::path& file) {
  struct stat st {};
  if (lookAt(file, st) && !S_ISREG(st.st_mode)) refuseKind(file, st.st_mode);
}

void copyToOwnFile(const std::filesystem::path& from, const std::filesystem::path& to) {
  const int in = readOwnFile(from);
  int out = -1;
  try {
    out = createOwnFile(to);
  } catch (...) {
    ::close(in);
    throw;
  }
  std::vector<char> block(1 << 20);
  std::string problem;
  for (;;) {
    const ssize_t n = ::read(in, block.data(), block.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      problem = "cannot read " + from.string() + ": " + reasonOf(errno);
      break;
    }
    if (n == 0) break;
    for (ssize_t done = 0; done < n && problem.empty();) {
      const ssize_t w = ::write(out, block.data() + done, static_cast<std::size_t>(n - done));
      if (w < 0 && errno == EINTR) continue;
      if (w < 0) problem = "cannot write " + to.string() + ": " + reasonOf(errno);
      done += w > 0 ? w : 0;
    }
    if (!problem.empty()) break;
  }
  ::close(in);
  if (::close(out) != 0 && problem.empty()) problem = "cannot write " + to.string() + ": " + reasonOf(errno);
  if (!problem.empty()) {
    ::unlink(to.c_str());
    throw std::runtime_error(problem);
  }
}

std::streamsize DescriptorStream::Buffer::xsputn(const char* s, std::streamsize n) {
  errno = 0;
  const std::streamsize written = stdio_filebuf::xsputn(s, n);
  if (written < n && error == 0) error = errno != 0 ? errno : EIO;
  return written;
}

DescriptorStream::Buffer::int_type DescriptorStream::Buffer::overflow(int_type c) {
  errno = 0;
  const int_type result = stdio_filebuf::overflow(c);
  if (traits_type::eq_int_type(result, traits_type::eof()) && error == 0) error = errno != 0 ? errno : EIO;
  return result;
}

int DescriptorStream::Buffer::sync() {
  errno = 0;
  const int result = stdio_filebuf::sync();
  if (result != 0 && error == 0) error = errno != 0 ? errno : EIO;
  return result;
}

std::string DescriptorStream::reason() const {
  return error() != 0 ? std::string(": ") + reasonOf(error()) : std::string();
}

DescriptorStream::DescriptorStream(int fd, std::ios::openmode mode)
    : buffer_(fd, mode | std::ios::binary), out_(&buffer_), in_(&buffer_) {}

bool DescriptorStream::flush() {
  out_.flush();
  if (!out_ && buffer_.error == 0) buffer_.error = EIO;
  return out_.good();
}

bool DescriptorStream::close() {
  if (!buffer_.is_open()) return buffer_.error == 0;
  bool ok = flush();
  errno = 0;
  if (buffer_.close() == nullptr) {
    ok = false;
    if (buffer_.error == 0) buffer_.error = errno != 0 ? errno : EIO;
  }
  return ok;
}

}  // namespace fracviz
