#pragma once
// An output folder that fracviz owns (docs/scenes.md, "What fracviz promises about your files").
// The marker file `.fracviz-run` in it says that fracviz made the folder and which run is in it
// (its run id and variants), and names the process that holds it: every run and restart holds an
// advisory lock (flock) on the marker from the moment it claims the folder until it exits, so a
// second fracviz on the same folder is refused before it changes anything.
#include "results/RunLayout.hpp"

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fracviz {

class RunFolderError : public std::runtime_error {
 public:
  RunFolderError(const std::string& message, bool badInput) : std::runtime_error(message), badInput_(badInput) {}
  // True: the folder is not one this run may use (exit 2); false: the system failed (exit 1).
  bool badInput() const { return badInput_; }

 private:
  bool badInput_;
};

class RunFolder {
 public:
  static constexpr const char* markerName = runMarkerName;

  // The folder `dir` (an existing, resolved directory) with its marker locked, or nothing if it
  // has no marker. Throws RunFolderError: the marker is not a regular file (a link, say), or
  // another process holds it ("in use by process N").
  static std::optional<RunFolder> lockExisting(const std::filesystem::path& dir);
  // A new marker in `dir`, locked; nothing if a marker is already there (another run may have
  // made it just now: lockExisting tells).
  static std::optional<RunFolder> createMarker(const std::filesystem::path& dir);

  RunFolder(RunFolder&& other) noexcept;
  RunFolder& operator=(RunFolder&& other) noexcept;
  RunFolder(const RunFolder&) = delete;
  RunFolder& operator=(const RunFolder&) = delete;
  ~RunFolder();  // releases the lock

  const std::filesystem::path& path() const { return dir_; }
  // What the marker says; empty for a marker that was never completed.
  const std::string& runId() const { return runId_; }
  const std::vector<std::string>& variants() const { return variants_; }

  // The entries other than the marker, relative to the folder, at most `limit` (0: all), in
  // directory order.
  std::vector<std::filesystem::path> entries(std::size_t limit) const;
  // The entries, at any depth, that are not in the run layout of the marker's variants (RunLayout),
  // symbolic links and other non-regular files included, at most `limit`; only `under` and what it
  // holds if that is given (a relative path; nothing if it is not there).
  std::vector<std::filesystem::path> foreignEntries(std::size_t limit, const std::filesystem::path& under = {}) const;
  // Removes the run's files: first the checkpoint and the summary, so that a folder cleared only
  // in part is never taken for a run that can be continued or is complete, then everything else
  // in the layout, deepest first. Only what foreignEntries() accepts is removed; throws
  // RunFolderError if anything else is found meanwhile or a removal fails.
  void clear();
  // Removes one variant's folder the same way (a run that starts it afresh on --restart).
  void clearVariant(const std::string& variant);
  // Writes the marker for the run that now holds the folder.
  void record(const std::string& runId, const std::string& version, const std::vector<std::string>& variants);

 private:
  RunFolder(std::filesystem::path dir, int fd);
  void readMarker();

  std::filesystem::path dir_;
  int fd_ = -1;
  std::string runId_;
  std::vector<std::string> variants_;
};

// A fresh run id: 128 random bits in hexadecimal.
std::string newRunId();

}  // namespace fracviz
