#pragma once
// A collision record in a checkpoint (engine/StateArchive.hpp), for both engines' save/restore.
#include "engine/CollisionRecord.hpp"
#include "engine/StateArchive.hpp"

namespace fracviz {

void putRecord(StateWriter& out, const CollisionRecord& r);
// Throws StateArchiveError for a value out of its range (id, end criterion, outcome, cluster size).
CollisionRecord getRecord(StateReader& in);

}  // namespace fracviz
