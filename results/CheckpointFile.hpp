#pragma once
// The restart file DIR/checkpoint.h5 (docs/scenes.md, "Checkpoint and restart"): what a run needs
// to continue exactly where it stood. HDF5, written as checkpoint.h5.partial and renamed, so a
// crash while writing leaves the previous checkpoint whole. Root attributes say what it is for a
// reader (h5dump -A): program, kind = "checkpoint", format_version, version, build, scene_source,
// variant, variant_index, time, checkpoint_every, run_id. Datasets (bytes, Fletcher-32
// checksummed): scene (the scene file's text), selection (the --variant names, JSON), files (the
// files the run continues and their lengths, JSON), summary (summary.json's document so far),
// engine (World::save) and outputs (RunRecorder::save). HDF5 stays in the implementation.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace fracviz {

// A file the checkpoint's run goes on writing, and how long it was then: a restart checks it
// before it touches anything.
struct RecordedFile {
  std::string path;  // relative to the output folder, without ".partial"
  std::uintmax_t length = 0;
};

struct Checkpoint {
  std::string runId;          // the run of the output folder it belongs to (RunFolder)
  std::vector<RecordedFile> files;
  std::string version;        // fracviz's version that wrote it
  std::string build;          // BuildInfo's description of that build
  std::string sceneSource;    // the scene file as named on the command line (for messages)
  std::string sceneText;      // its content
  std::vector<std::string> selection;  // --variant names; empty: every variant
  double checkpointEvery = 0;  // simulated seconds between checkpoints (0: only when stopped)
  std::size_t variantIndex = 0;  // the run in progress, in the selected runs
  std::string variant;           // its name
  double time = 0;               // its simulated time
  std::string summary;           // summary.json with the runs finished before this one
  // The run's state; both empty when the checkpoint is at the start of the run (the runs before
  // it finished, this one starts afresh).
  std::vector<unsigned char> engine;
  std::vector<unsigned char> outputs;
};

// Writes `file` atomically. Throws std::runtime_error naming the file and HDF5's reason.
void writeCheckpoint(const std::filesystem::path& file, const Checkpoint& checkpoint);

// Reads `file`. Throws std::runtime_error naming it: unreadable, not a fracviz checkpoint, another
// format version, or damaged (checksum).
Checkpoint readCheckpoint(const std::filesystem::path& file);

}  // namespace fracviz
