#include "engine/CollisionLog.hpp"

#include <algorithm>

namespace fracviz {

CollisionLog sortedById(std::span<const CollisionRecord> log) {
  CollisionLog sorted(log.begin(), log.end());
  std::sort(sorted.begin(), sorted.end(), [](const CollisionRecord& a, const CollisionRecord& b) { return a.id < b.id; });
  return sorted;
}

}  // namespace fracviz
