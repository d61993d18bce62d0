#pragma once
// The collision log of a run: every ended collision's record, in the order the engine logged them,
// and in order of id once the run is finished (Simulation::finish), as the outputs write it. It lives
// in memory until the run writes it, and grows to hundreds of megabytes on a large packing, hence
// its allocator (engine/contact/LargePageAllocator.hpp).
#include "engine/contact/CollisionRecord.hpp"
#include "engine/contact/LargePageAllocator.hpp"

#include <vector>

namespace fracviz {

using CollisionLog = std::vector<CollisionRecord, LargePageAllocator<CollisionRecord>>;

}  // namespace fracviz
