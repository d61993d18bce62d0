#pragma once
// The collision log an engine keeps in memory: every ended collision's record, in the order the
// engine logged them, and in order of id once the run is finished (Simulation::finish). A run of
// fracviz streams its records to the outputs instead (engine/contact/CollisionSink.hpp), and the engine
// then keeps here only the few World holds back for id order; without a sink (tests, tools) it
// holds the whole log, hundreds of megabytes on a large packing, hence its allocator
// (engine/contact/LargePageAllocator.hpp).
#include "engine/contact/CollisionRecord.hpp"
#include "engine/contact/LargePageAllocator.hpp"

#include <vector>

namespace fracviz {

using CollisionLog = std::vector<CollisionRecord, LargePageAllocator<CollisionRecord>>;

}  // namespace fracviz
