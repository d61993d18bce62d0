#pragma once
// The pieces both engines' checkpoints share (engine/core/StateArchive.hpp): the header that says which
// engine saved the state and for how many bodies, the per-sphere matrices, and the collision record.
#include "engine/contact/CollisionRecord.hpp"
#include "engine/core/StateArchive.hpp"

#include <cstddef>
#include <cstdint>

namespace fracviz {

void putHeader(StateWriter& out, std::uint32_t tag, std::int64_t format, std::size_t spheres, std::size_t walls);
// Throws StateArchiveError unless the state was saved by this engine (tag, `what` naming it), in
// this format, for this many spheres and walls.
void expectHeader(StateReader& in, std::uint32_t tag, const char* what, std::int64_t format, std::size_t spheres,
                  std::size_t walls);

// A 3 x N matrix of per-sphere values: throws StateArchiveError unless it has `spheres` columns.
Eigen::Matrix3Xd getSphereMatrix(StateReader& in, std::size_t spheres);

void putRecord(StateWriter& out, const CollisionRecord& r);
// Throws StateArchiveError for a value out of its range (id, end criterion, outcome, cluster size).
CollisionRecord getRecord(StateReader& in);

}  // namespace fracviz
