#include "app/OutputDirectory.hpp"

#include <pwd.h>
#include <unistd.h>

#include <cstdlib>
#include <optional>

namespace fracviz {

namespace fs = std::filesystem;

namespace {

std::string named(const fs::path& dir) { return "output directory " + dir.string(); }

// `inner` is `outer` or lies below it; both are resolved paths.
bool within(const fs::path& inner, const fs::path& outer) {
  auto ai = inner.begin();
  for (auto bi = outer.begin(); bi != outer.end(); ++bi, ++ai)
    if (ai == inner.end() || *ai != *bi) return false;
  return true;
}

fs::path resolved(const fs::path& dir) {
  std::error_code ec;
  fs::path real = fs::canonical(dir, ec);
  if (ec) throw OutputDirectoryError("cannot resolve " + named(dir) + ": " + ec.message(), true);
  return real;
}

// The home folders of the user: $HOME and the password database's, where they resolve.
std::vector<fs::path> homes() {
  std::vector<fs::path> found;
  std::error_code ec;
  if (const char* home = std::getenv("HOME"); home && *home)
    if (fs::path real = fs::canonical(home, ec); !ec) found.push_back(real);
  if (const passwd* entry = getpwuid(getuid()); entry && entry->pw_dir && *entry->pw_dir)
    if (fs::path real = fs::canonical(entry->pw_dir, ec); !ec) found.push_back(real);
  return found;
}

// Why `real` must never be cleared, or nothing. A place that cannot be resolved counts against it.
std::optional<std::string> protectedPlace(const fs::path& real, const fs::path& sceneFile) {
  if (real == real.root_path()) return "it is the root folder";
  for (const fs::path& home : homes())
    if (real == home) return "it is the home folder";
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (ec) return "the current directory cannot be resolved (" + ec.message() + ")";
  const fs::path cwdReal = fs::canonical(cwd, ec);
  if (ec) return "the current directory cannot be resolved (" + ec.message() + ")";
  if (within(cwdReal, real)) return cwdReal == real ? "it is the current directory" : "it holds the current directory";
  const fs::path scene = fs::canonical(sceneFile, ec);
  if (ec) return "the scene file " + sceneFile.string() + " cannot be resolved (" + ec.message() + ")";
  if (within(scene, real)) return "it holds the scene file " + sceneFile.string();
  return std::nullopt;
}

std::string listed(const std::vector<fs::path>& entries, std::size_t shown) {
  std::string text;
  for (std::size_t k = 0; k < entries.size() && k < shown; ++k) text += (k ? ", " : "") + entries[k].string();
  if (entries.size() > shown) text += ", ...";
  return text;
}

constexpr std::size_t namedEntries = 5;

// A folder with no marker, or none usable: claimed if empty, else refused with what is in it.
RunFolder claimUnmarked(const fs::path& dir, const fs::path& real, bool force) {
  std::error_code ec;
  std::vector<fs::path> inside;
  for (fs::directory_iterator it(real, ec), end; !ec && it != end && inside.size() <= namedEntries; it.increment(ec))
    inside.push_back(it->path().filename());
  if (ec) throw OutputDirectoryError("cannot read " + named(dir) + ": " + ec.message(), false);
  if (!inside.empty()) {
    if (!force) throw OutputDirectoryError(named(dir) + " is not empty; use --force to replace its content", true);
    throw OutputDirectoryError("--force: refusing to clear " + named(dir) + ": fracviz did not write it (it has no " +
                                   RunFolder::markerName + " file); it holds " + listed(inside, namedEntries),
                               true);
  }
  if (std::optional<RunFolder> made = RunFolder::createMarker(real)) return std::move(*made);
  if (std::optional<RunFolder> raced = RunFolder::lockExisting(real)) return std::move(*raced);
  throw OutputDirectoryError("cannot claim " + named(dir) + ": its marker came and went", false);
}

}  // namespace

RunFolder prepareOutputDirectory(const fs::path& dir, bool force, const fs::path& sceneFile,
                                 const std::vector<std::string>& variants, const std::string& version) {
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (!fs::exists(status)) {
    fs::create_directories(dir, ec);
    if (ec) throw OutputDirectoryError("cannot create " + named(dir) + ": " + ec.message(), false);
  } else if (!fs::is_directory(status)) {
    throw OutputDirectoryError(named(dir) + " exists and is not a directory", false);
  }
  const fs::path real = resolved(dir);
  std::optional<RunFolder> folder = RunFolder::lockExisting(real);
  if (!folder) folder = claimUnmarked(dir, real, force);
  if (!folder->entries(1).empty()) {
    if (!force) throw OutputDirectoryError(named(dir) + " is not empty; use --force to replace its content", true);
    if (std::optional<std::string> why = protectedPlace(real, sceneFile))
      throw OutputDirectoryError("--force: refusing to clear " + named(dir) + ": " + *why, true);
    const std::vector<fs::path> foreign = folder->foreignEntries(namedEntries + 1);
    if (!foreign.empty())
      throw OutputDirectoryError("--force: refusing to clear " + named(dir) + ": it holds " + listed(foreign, namedEntries) +
                                     ", which fracviz did not write; move them elsewhere first",
                                 true);
    folder->clear();
  }
  folder->record(newRunId(), version, variants);
  return std::move(*folder);
}

RunFolder reopenOutputDirectory(const fs::path& dir, const Checkpoint& checkpoint, const std::string& version) {
  const std::string& runId = checkpoint.runId;
  std::optional<RunFolder> folder = RunFolder::lockExisting(resolved(dir));
  if (!folder)
    throw OutputDirectoryError(named(dir) + " has no " + std::string(RunFolder::markerName) +
                                   " file: it is not the folder of the run that wrote the checkpoint",
                               true);
  if (folder->runId() != runId)
    throw OutputDirectoryError("the checkpoint belongs to run " + runId + ", but " + named(dir) + " holds run " +
                                   (folder->runId().empty() ? std::string("(none)") : folder->runId()) +
                                   ": it was copied from another run's folder",
                               true);
  for (const RecordedFile& recorded : checkpoint.files) {
    // As AtomicFile continues it: the .partial of a killed run, else the file a stopped run completed.
    const fs::path target = folder->path() / recorded.path, partial = target.string() + ".partial";
    std::error_code ec;
    const fs::path file = fs::exists(fs::symlink_status(partial, ec)) ? partial : target;
    const fs::file_status status = fs::symlink_status(file, ec);
    if (!fs::is_regular_file(status))
      throw OutputDirectoryError(named(dir) + ": " + file.lexically_relative(folder->path()).string() +
                                     (fs::is_symlink(status) ? " is a symbolic link, not a file fracviz wrote"
                                      : fs::exists(status)   ? " is not a regular file"
                                                             : " is not there any more"),
                                 true);
    const std::uintmax_t length = fs::file_size(file, ec);
    if (ec || length < recorded.length)
      throw OutputDirectoryError(named(dir) + ": " + recorded.path + (file == partial ? ".partial" : "") + " has " +
                                     std::to_string(length) + " bytes, fewer than the " +
                                     std::to_string(recorded.length) +
                                     " it had at the checkpoint: the folder's files are not the checkpoint's",
                                 true);
  }
  const std::vector<std::string> variants = folder->variants();
  folder->record(runId, version, variants);
  return std::move(*folder);
}

RunFolder lockResultsDirectory(const fs::path& dir) {
  std::optional<RunFolder> folder = RunFolder::lockExisting(resolved(dir));
  if (!folder)
    throw OutputDirectoryError(named(dir) + " has no " + std::string(RunFolder::markerName) +
                                   " file: it holds no results of a fracviz run",
                               true);
  return std::move(*folder);
}

}  // namespace fracviz
