#pragma once
// The output directory, claimed before a run starts (docs/scenes.md, "What fracviz promises about
// your files"). A run writes only into a folder that is new, empty, or marked as fracviz's own by
// its `.fracviz-run` file (RunFolder), and holds that folder locked until it exits. --force clears
// a marked folder of the files of the run it holds, and only of those.
#include "results/CheckpointFile.hpp"
#include "results/RunFolder.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace fracviz {

using OutputDirectoryError = RunFolderError;

// Claims `dir` for a new run of `variants` and records a fresh run id in its marker.
// Refused (bad input): `dir` holds anything but the marker without `force`; with `force`, it has no
// marker, holds anything outside the marked run's layout (the first entries are named), or is /,
// the home folder, the current directory or one of its parents, or holds `sceneFile`; its path or
// the current directory cannot be resolved; another process holds it. Cannot be created, read,
// cleared or written: a runtime error.
RunFolder prepareOutputDirectory(const std::filesystem::path& dir, bool force, const std::filesystem::path& sceneFile,
                                 const std::vector<std::string>& variants, const std::string& version);

// The folder of the run that wrote `checkpoint` (--restart), locked, before anything in it is
// touched. Refused (bad input): no marker, another run's marker, another process holds it, or a
// file the checkpoint continues is missing, not a regular file, or shorter than it recorded.
RunFolder reopenOutputDirectory(const std::filesystem::path& dir, const Checkpoint& checkpoint, const std::string& version);

// The folder that --draw-only draws into, locked: it must hold a run's marker.
RunFolder lockResultsDirectory(const std::filesystem::path& dir);

}  // namespace fracviz
