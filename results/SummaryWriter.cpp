#include "results/SummaryWriter.hpp"

#include "results/AtomicFile.hpp"
#include "results/BuildInfo.hpp"
#include "results/PairLabel.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fracviz {

namespace {
using Json = nlohmann::ordered_json;
Json number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }
}  // namespace

SummaryWriter::SummaryWriter(std::filesystem::path file, const std::string& scene, const std::string& version,
                             const std::vector<RunSpec>& runs)
    : file_(std::move(file)) {
  Json variants = Json::array();
  for (const RunSpec& run : runs)
    variants.push_back({{"name", run.name}, {"description", run.description}, {"complete", false}, {"pending", true}});
  document_ = {{"scene", scene},
               {"version", version},
               {"build", buildDescription()},
               {"complete", runs.empty()},
               {"variants", std::move(variants)}};
}

void SummaryWriter::record(Json entry) {
  Json& variants = document_["variants"];
  auto same = std::find_if(variants.begin(), variants.end(), [&](const Json& v) { return v.at("name") == entry.at("name"); });
  if (same != variants.end())
    *same = std::move(entry);
  else  // not among the runs given at the start: listed after them
    variants.push_back(std::move(entry));
  document_["complete"] = std::all_of(variants.begin(), variants.end(), [](const Json& v) { return v.at("complete") == true; });
}

void SummaryWriter::add(const RunSpec& run, const Simulation& world, const CollisionTally& tally, bool complete) {
  Json entry = {{"name", run.name},
                {"description", run.description},
                {"complete", complete},
                {"time_reached", world.time()},
                {"steps", world.stepCount()},
                {"events", world.eventCount()},
                {"collisions_beyond_radius", tally.beyondRadius()}};
  if (tally.listing()) {
    Json collisions = Json::array();
    for (const CollisionRecord& r : tally.records()) {
      const bool finished = r.end != EndCriterion::Unfinished;
      collisions.push_back({{"id", r.id},
                            {"pair", pairLabel(r)},
                            {"t_begin", number(r.beginTime)},
                            {"t_end", number(r.endTime)},
                            {"collisional_time", number(r.collisionalTime())},
                            {"restitution", finished ? number(r.restitution()) : Json(nullptr)},
                            {"residual_overlap", number(r.residualOverlap)},
                            {"peak_force", number(r.peakForce)},
                            {"beyond_radius", r.beyondRadius},
                            {"end_criterion", std::string(toString(r.end))},
                            {"outcome", std::string(toString(r.outcome))}});
    }
    entry["collisions"] = std::move(collisions);
  } else {  // a dense packing ends millions: counts here, every one of them in collisions.csv
    Json ends = Json::object(), outcomes = Json::object();
    for (const auto& [end, n] : tally.endCriteria()) ends[std::string(toString(end))] = n;
    for (const auto& [outcome, n] : tally.outcomes()) outcomes[std::string(toString(outcome))] = n;
    entry["collision_count"] = tally.count();
    entry["end_criteria"] = std::move(ends);
    entry["outcomes"] = std::move(outcomes);
  }
  record(std::move(entry));
}

void SummaryWriter::addFailed(const RunSpec& run, double timeReached, const std::string& error) {
  record({{"name", run.name},
          {"description", run.description},
          {"complete", false},
          {"time_reached", timeReached},
          {"error", error}});
}

void SummaryWriter::write() const {
  AtomicFile out(file_);
  out.stream() << document_.dump(2) << '\n';
  out.commit();
}

void SummaryWriter::restore(const std::string& text) {
  Json document = Json::parse(text, nullptr, false);
  if (!document.is_object() || !document.contains("variants") || !document["variants"].is_array())
    throw std::runtime_error("the checkpoint's summary is not a summary.json document");
  document_ = std::move(document);
}

}  // namespace fracviz
