#pragma once
// The pieces both engines' checkpoints share (engine/core/StateArchive.hpp): the header that says which
// engine saved the state and for how many bodies, the per-sphere matrices, the collision record and a
// contact's friction.
#include "engine/contact/CollisionRecord.hpp"
#include "engine/core/StateArchive.hpp"
#include "engine/friction/Friction.hpp"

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

// A contact's friction as both engines keep it: its state, its carried frame, the tangential force
// on i and the constraint's size before the mu_s N bound. get: throws StateArchiveError for a state
// out of range.
void putFriction(StateWriter& out, FrictionState state, const ContactFrame& frame, const Vec3& force, double required);
void getFriction(StateReader& in, FrictionState& state, ContactFrame& frame, Vec3& force, double& required);
// Throws StateArchiveError for a value out of its range (id, end criterion, outcome, cluster size).
CollisionRecord getRecord(StateReader& in);

}  // namespace fracviz
