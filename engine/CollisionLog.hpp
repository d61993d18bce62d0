#pragma once
// The collision log of a run: every ended collision's record, in the order the engine logged them.
// It lives in memory until the run writes it, and grows to hundreds of megabytes on a large
// packing, hence its allocator (engine/LargePageAllocator.hpp).
#include "engine/CollisionRecord.hpp"
#include "engine/LargePageAllocator.hpp"

#include <span>
#include <vector>

namespace fracviz {

using CollisionLog = std::vector<CollisionRecord, LargePageAllocator<CollisionRecord>>;

// A copy of the log in order of id, as the outputs list it: World numbers a collision at its begin
// and logs it at its end, so its log is not in that order (PackingWorld's is).
CollisionLog sortedById(std::span<const CollisionRecord> log);

}  // namespace fracviz
