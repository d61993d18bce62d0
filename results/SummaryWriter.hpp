#pragma once
// summary.json (docs/scenes.md):
// {"scene", "version", "variants": [{"name", "description", "steps", "events", "collisions": [{"id",
//  "pair", "t_begin", "t_end", "collisional_time", "restitution", "residual_overlap", "peak_force",
//  "end_criterion", "outcome"}]}]} with keys in this order; NaN is written null. An unfinished
// collision (still going when the run ended) has no t_end, collisional_time or restitution (null).
#include "engine/World.hpp"
#include "scene/Scene.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace fracviz {

class SummaryWriter {
 public:
  SummaryWriter(std::filesystem::path file, const std::string& scene, const std::string& version);

  // A finished run (after world.finish()).
  void add(const RunSpec& run, const World& world);

  // (Re)write the file atomically with the runs added so far.
  void write() const;

  const nlohmann::ordered_json& document() const { return document_; }

 private:
  std::filesystem::path file_;
  nlohmann::ordered_json document_;
};

}  // namespace fracviz
