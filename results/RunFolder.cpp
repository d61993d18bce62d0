#include "results/RunFolder.hpp"

#include "results/RunLayout.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>
#include <sstream>

namespace fracviz {

namespace fs = std::filesystem;

namespace {

constexpr const char* header = "fracviz run folder";
constexpr int markerFormat = 1;
constexpr std::size_t markerLimit = 1 << 20;  // far more than any scene's variant names

std::string reason() { return std::strerror(errno); }

std::string readAll(int fd) {
  std::string text;
  char buffer[4096];
  for (off_t at = 0; text.size() < markerLimit;) {
    const ssize_t n = pread(fd, buffer, sizeof buffer, at);
    if (n <= 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    at += n;
  }
  return text;
}

// The values of the lines "key value" in `text`, in order.
std::vector<std::string> fields(const std::string& text, const std::string& key) {
  std::vector<std::string> values;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind(key + ' ', 0) == 0) values.push_back(line.substr(key.size() + 1));
  return values;
}

// The value of the first such line, or "".
std::string field(const std::string& text, const std::string& key) {
  const std::vector<std::string> values = fields(text, key);
  return values.empty() ? std::string() : values.front();
}

// An entry fracviz may have written: a folder or a regular file (never a link) that the run layout
// of `variants` names.
bool runEntry(const fs::file_status& status, const fs::path& relative, const std::vector<std::string>& variants) {
  const bool isDirectory = fs::is_directory(status);
  return (isDirectory || fs::is_regular_file(status)) && inRunLayout(relative, isDirectory, variants);
}

}  // namespace

RunFolder::RunFolder(fs::path dir, int fd) : dir_(std::move(dir)), fd_(fd) {}

RunFolder::RunFolder(RunFolder&& other) noexcept
    : dir_(std::move(other.dir_)), fd_(other.fd_), runId_(std::move(other.runId_)), variants_(std::move(other.variants_)) {
  other.fd_ = -1;
}

RunFolder& RunFolder::operator=(RunFolder&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    dir_ = std::move(other.dir_);
    fd_ = other.fd_;
    runId_ = std::move(other.runId_);
    variants_ = std::move(other.variants_);
    other.fd_ = -1;
  }
  return *this;
}

RunFolder::~RunFolder() {
  if (fd_ >= 0) ::close(fd_);  // the lock goes with the last descriptor
}

std::optional<RunFolder> RunFolder::lockExisting(const fs::path& dir) {
  const fs::path marker = dir / markerName;
  const int fd = ::open(marker.c_str(), O_RDWR | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ENOENT) return std::nullopt;
    if (errno == ELOOP)
      throw RunFolderError(marker.string() + " is a symbolic link, not the marker fracviz writes: refusing to use " +
                               dir.string(),
                           true);
    throw RunFolderError("cannot open " + marker.string() + ": " + reason(), false);
  }
  RunFolder folder(dir, fd);
  struct stat status {};
  if (fstat(fd, &status) != 0 || !S_ISREG(status.st_mode))
    throw RunFolderError(marker.string() + " is not a regular file, not the marker fracviz writes: refusing to use " +
                             dir.string(),
                         true);
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (errno != EWOULDBLOCK) throw RunFolderError("cannot lock " + marker.string() + ": " + reason(), false);
    const std::string holder = field(readAll(fd), "process");
    throw RunFolderError("output directory " + dir.string() + " is in use by " +
                             (holder.empty() ? std::string("another process") : "process " + holder) +
                             " (a fracviz run or restart): wait for it to end",
                         true);
  }
  folder.readMarker();
  return folder;
}

std::optional<RunFolder> RunFolder::createMarker(const fs::path& dir) {
  const fs::path marker = dir / markerName;
  const int fd = ::open(marker.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) {
    if (errno == EEXIST) return std::nullopt;
    throw RunFolderError("cannot create " + marker.string() + ": " + reason(), false);
  }
  RunFolder folder(dir, fd);
  if (flock(fd, LOCK_EX | LOCK_NB) != 0)  // another run opened the new marker first: it holds the folder
    throw RunFolderError("output directory " + dir.string() + " is in use by another process (a fracviz run): wait for it to end",
                         true);
  return folder;
}

void RunFolder::readMarker() {
  const std::string text = readAll(fd_);
  if (text.empty()) return;  // made, and its run failed before it said anything
  if (text.rfind(std::string(header) + '\n', 0) != 0)
    throw RunFolderError((dir_ / markerName).string() + " is not the marker fracviz writes: refusing to use " + dir_.string(),
                         true);
  if (const std::vector<std::string> runs = fields(text, "run"); !runs.empty()) runId_ = runs.back();
  variants_ = fields(text, "variant");
}

std::vector<fs::path> RunFolder::entries(std::size_t limit) const {
  std::vector<fs::path> found;
  std::error_code ec;
  for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename() == markerName) continue;
    found.push_back(it->path().filename());
    if (limit > 0 && found.size() >= limit) break;
  }
  if (ec) throw RunFolderError("cannot read output directory " + dir_.string() + ": " + ec.message(), false);
  return found;
}

std::vector<fs::path> RunFolder::foreignEntries(std::size_t limit, const fs::path& under) const {
  std::vector<fs::path> foreign;
  if (!under.empty()) {  // the entry itself first, as its folder's walk would see it
    std::error_code ec;
    const fs::file_status status = fs::symlink_status(dir_ / under, ec);
    if (!fs::exists(status)) return foreign;
    if (!fs::is_directory(status) || !runEntry(status, under, variants_)) return {under};
  }
  // Depth first; a folder outside the layout is one foreign entry, not searched further.
  auto visit = [&](auto& self, const fs::path& relative) -> void {
    std::error_code ec;
    for (fs::directory_iterator it(dir_ / relative, ec), end; !ec && it != end; it.increment(ec)) {
      if (limit > 0 && foreign.size() >= limit) return;
      const fs::path child = relative / it->path().filename();
      if (child == markerName) continue;
      const fs::file_status status = it->symlink_status(ec);
      if (ec) throw RunFolderError("cannot read " + it->path().string() + ": " + ec.message(), false);
      if (!runEntry(status, child, variants_))
        foreign.push_back(child);
      else if (fs::is_directory(status))
        self(self, child);
    }
    if (ec) throw RunFolderError("cannot read " + (dir_ / relative).string() + ": " + ec.message(), false);
  };
  visit(visit, under);
  return foreign;
}

namespace {

// Removes `relative` below `dir` and everything under it, each entry only if the layout names it:
// anything else, found after foreignEntries() said there was none, stops the clearing, named.
void removeRunTree(const fs::path& dir, const fs::path& relative, const std::vector<std::string>& variants) {
  std::error_code ec;
  const fs::file_status status = fs::symlink_status(dir / relative, ec);
  if (ec) return;  // gone already
  const bool isDirectory = fs::is_directory(status);
  if (!runEntry(status, relative, variants))
    throw RunFolderError("cannot clear output directory " + dir.string() + ": " + relative.string() +
                             " appeared while it was cleared, and fracviz did not write it",
                         true);
  if (isDirectory) {
    std::vector<fs::path> children;
    for (fs::directory_iterator it(dir / relative, ec), end; !ec && it != end; it.increment(ec))
      children.push_back(relative / it->path().filename());
    if (ec) throw RunFolderError("cannot read " + (dir / relative).string() + ": " + ec.message(), false);
    for (const fs::path& child : children) removeRunTree(dir, child, variants);
  }
  const fs::path full = dir / relative;
  if ((isDirectory ? ::rmdir(full.c_str()) : ::unlink(full.c_str())) != 0 && errno != ENOENT)
    throw RunFolderError("cannot clear output directory " + dir.string() + ": " + full.string() + ": " + reason(), false);
}

}  // namespace

void RunFolder::clear() {
  if (!foreignEntries(1).empty())
    throw RunFolderError("output directory " + dir_.string() + " holds files fracviz did not write", true);
  for (const char* first : {"checkpoint.h5", "checkpoint.h5.partial", "summary.json", "summary.json.partial"})
    removeRunTree(dir_, first, variants_);
  for (const fs::path& entry : entries(0)) removeRunTree(dir_, entry, variants_);
}

void RunFolder::clearVariant(const std::string& variant) {
  if (const std::vector<fs::path> foreign = foreignEntries(1, variant); !foreign.empty())
    throw RunFolderError("cannot run variant " + variant + " afresh: " + (dir_ / foreign.front()).string() +
                             " is not a file fracviz wrote",
                         true);
  removeRunTree(dir_, variant, variants_);
}

void RunFolder::record(const std::string& runId, const std::string& version, const std::vector<std::string>& variants) {
  std::ostringstream text;
  text << header << '\n'
       << "format " << markerFormat << '\n'
       << "run " << runId << '\n'
       << "version " << version << '\n'
       << "process " << getpid() << '\n';
  for (const std::string& variant : variants) text << "variant " << variant << '\n';
  const std::string bytes = text.str();
  const fs::path marker = dir_ / markerName;
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, bytes.data(), bytes.size(), 0) != static_cast<ssize_t>(bytes.size()))
    throw RunFolderError("cannot write " + marker.string() + ": " + reason(), false);
  runId_ = runId;
  variants_ = variants;
}

std::string newRunId() {
  std::random_device random;
  char text[33];
  std::snprintf(text, sizeof text, "%08x%08x%08x%08x", random(), random(), random(), random());
  return text;
}

}  // namespace fracviz
