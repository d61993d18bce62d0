#pragma once
// collisions.csv: the collision log, one row per collision in order of id (docs/physics.md):
// id,first,second,with_wall,t_begin,t_end,collisional_time,end_criterion,outcome,deformed,
// peak_force,min_force,peak_overlap,residual_overlap,reference_overlap,u_normal_begin,u_normal_end,
// restitution. Booleans are 0/1; NaN is written `nan`. An unfinished collision (still going when the
// run ended) has t_end, collisional_time and restitution nan; its residual_overlap and u_normal_end
// are the values at the end of the run.
#include "engine/contact/CollisionRecord.hpp"

#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace fracviz {

// The header line, with its newline.
extern const std::string_view collisionLogHeader;

// Appends `r`'s row, with its newline, to `line`: the one format of collisions.csv, whether the log
// is written at once or streamed (results/CollisionStream).
void appendCollisionRow(std::string& line, const CollisionRecord& r);

// `log` in order of id, as Simulation::finish leaves it: the rows are written as they come.
void writeCollisionLog(const std::filesystem::path& file, std::span<const CollisionRecord> log);

}  // namespace fracviz
