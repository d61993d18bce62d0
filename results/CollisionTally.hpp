#pragma once
// What summary.json says of a run's collisions, gathered as the records arrive so that no log is
// kept: every record when the run lists them (output.summaryCollisions, the small paper scenes),
// else the count and the counts by end criterion and by outcome, in the order each name first
// occurred (the order of the keys in summary.json).
#include "engine/contact/CollisionRecord.hpp"
#include "engine/core/StateArchive.hpp"

#include <cstddef>
#include <utility>
#include <vector>

namespace fracviz {

class CollisionTally {
 public:
  explicit CollisionTally(bool listed) : listed_(listed) {}

  void add(const CollisionRecord& r);  // in order of id

  bool listing() const { return listed_; }
  std::size_t count() const { return count_; }
  std::size_t beyondRadius() const { return beyondRadius_; }  // records with beyondRadius
  const std::vector<CollisionRecord>& records() const { return records_; }  // empty unless listing()
  const std::vector<std::pair<EndCriterion, std::size_t>>& endCriteria() const { return ends_; }
  const std::vector<std::pair<Outcome, std::size_t>>& outcomes() const { return outcomes_; }

  // Checkpoints: restore() reads what save() wrote, into a tally built with the same `listed`.
  void save(StateWriter& out) const;
  void restore(StateReader& in);

 private:
  bool listed_;
  std::size_t count_ = 0, beyondRadius_ = 0;
  std::vector<CollisionRecord> records_;
  std::vector<std::pair<EndCriterion, std::size_t>> ends_;
  std::vector<std::pair<Outcome, std::size_t>> outcomes_;
};

}  // namespace fracviz
