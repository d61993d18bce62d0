#pragma once
// summary.json (docs/output-format.md, "summary.json"):
// {"scene", "version", "build", "complete", "variants": [{"name", "description", "complete",
//  "time_reached", "steps", "events", "collisions_beyond_radius", "collisions": [{"id", "pair",
//  "t_begin", "t_end", "collisional_time", "restitution", "residual_overlap", "peak_force",
//  "beyond_radius", "end_criterion", "outcome"}]}]} with keys in this order; NaN is written null. An unfinished collision (still going
// when the run ended) has no t_end, collisional_time or restitution (null). Every selected variant
// is listed from the start, in order: one whose results are not in yet is {"name", "description",
// "complete": false, "pending": true}, so that a file left by a process killed outright (SIGKILL,
// a crash) never reads as a finished scene. `complete` is false for a run stopped early (SIGINT,
// SIGTERM, SIGHUP); at the top it is true only once every variant is listed complete;
// `time_reached` is the simulated time a run got to. A failed run is {"name", "description",
// "complete": false, "time_reached", "error"}. With output.summaryCollisions false, "collisions"
// gives way to "collision_count", "end_criteria" and "outcomes" (counts by name); collisions.csv
// still lists every collision.
#include "engine/simulation/Simulation.hpp"
#include "results/CollisionTally.hpp"
#include "scene/Scene.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace fracviz {

class SummaryWriter {
 public:
  // `runs`: the selected variants, listed as pending until add() or addFailed() gives their results.
  SummaryWriter(std::filesystem::path file, const std::string& scene, const std::string& version,
                const std::vector<RunSpec>& runs);

  // A run after world.finish(), with its collisions as tallied while they were logged
  // (RunRecorder::collisions()); `complete` is false if it was stopped before its duration.
  void add(const RunSpec& run, const Simulation& world, const CollisionTally& collisions, bool complete = true);

  // A run that failed (a non-finite state, an I/O error): listed with complete = false, the time
  // it reached and the error; the scene is marked incomplete.
  void addFailed(const RunSpec& run, double timeReached, const std::string& error);

  // (Re)write the file atomically with the runs added so far.
  void write() const;

  const nlohmann::ordered_json& document() const { return document_; }

  // Checkpoints: the document so far as text, and back (throws std::runtime_error if `text` is not
  // a summary document).
  std::string text() const { return document_.dump(); }
  void restore(const std::string& text);

 private:
  // Puts `entry` in the place of the variant of its name and sets the top-level `complete`.
  void record(nlohmann::ordered_json entry);

  std::filesystem::path file_;
  nlohmann::ordered_json document_;
};

}  // namespace fracviz
