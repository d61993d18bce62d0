#include "results/CollisionTally.hpp"

#include "engine/contact/EngineArchive.hpp"

#include <algorithm>

namespace fracviz {

namespace {
constexpr std::uint32_t tallyTag = 0x54414C59;  // "TALY"

template <class Name>
void tallyName(std::vector<std::pair<Name, std::size_t>>& counts, Name name) {
  auto at = std::find_if(counts.begin(), counts.end(), [&](const auto& c) { return c.first == name; });
  if (at == counts.end())
    counts.emplace_back(name, 1);
  else
    ++at->second;
}

template <class Name>
void putCounts(StateWriter& out, const std::vector<std::pair<Name, std::size_t>>& counts) {
  out.putSize(counts.size());
  for (const auto& [name, n] : counts) {
    out.putInt(static_cast<int>(name));
    out.putCount(n);
  }
}

template <class Name>
std::vector<std::pair<Name, std::size_t>> getCounts(StateReader& in, Name last, const char* what) {
  std::vector<std::pair<Name, std::size_t>> counts(in.getSize());
  for (auto& [name, n] : counts) {
    name = static_cast<Name>(in.getInt(0, static_cast<int>(last), what));
    n = static_cast<std::size_t>(in.getCount());
  }
  return counts;
}
}  // namespace

void CollisionTally::add(const CollisionRecord& r) {
  ++count_;
  if (r.beyondRadius) ++beyondRadius_;
  if (listed_) {
    records_.push_back(r);
    return;
  }
  tallyName(ends_, r.end);
  tallyName(outcomes_, r.outcome);
}

void CollisionTally::save(StateWriter& out) const {
  out.putTag(tallyTag);
  out.putCount(count_);
  out.putCount(beyondRadius_);
  out.putSize(records_.size());
  for (const CollisionRecord& r : records_) putRecord(out, r);
  putCounts(out, ends_);
  putCounts(out, outcomes_);
}

void CollisionTally::restore(StateReader& in) {
  in.expectTag(tallyTag, "the summary's collisions");
  const std::uintmax_t total = in.getCount(), beyondRadius = in.getCount();
  std::vector<CollisionRecord> records(in.getSize());
  for (CollisionRecord& r : records) r = getRecord(in);
  auto ends = getCounts(in, EndCriterion::Unfinished, "an end criterion");
  auto outcomes = getCounts(in, Outcome::Unfinished, "an outcome");
  if (records.empty() != !listed_ && total > 0)
    throw StateArchiveError("the checkpoint's summary collisions do not fit the scene's output.summaryCollisions");
  count_ = static_cast<std::size_t>(total);
  beyondRadius_ = static_cast<std::size_t>(beyondRadius);
  records_ = std::move(records);
  ends_ = std::move(ends);
  outcomes_ = std::move(outcomes);
}

}  // namespace fracviz
