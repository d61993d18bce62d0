#include "results/CollisionLogWriter.hpp"

#include "results/AtomicFile.hpp"
#include "results/CsvNumber.hpp"

#include <string>

namespace fracviz {

const std::string_view collisionLogHeader =
    "id,first,second,with_wall,t_begin,t_end,collisional_time,end_criterion,outcome,deformed,"
    "peak_force,min_force,peak_overlap,residual_overlap,reference_overlap,u_normal_begin,"
    "u_normal_end,restitution\n";

void appendCollisionRow(std::string& line, const CollisionRecord& r) {
  auto number = [&](double x) {
    appendNumber(line, x);
    line += ',';
  };
  auto integer = [&](long long x) {
    appendNumber(line, x);
    line += ',';
  };
  auto text = [&](std::string_view s) {
    line += s;
    line += ',';
  };
  integer(r.id);
  integer(r.first);
  integer(r.second);
  integer(r.withWall ? 1 : 0);
  number(r.beginTime);
  number(r.endTime);
  number(r.collisionalTime());
  text(toString(r.end));
  text(toString(r.outcome));
  integer(r.deformed ? 1 : 0);
  number(r.peakForce);
  number(r.minForce);
  number(r.peakOverlap);
  number(r.residualOverlap);
  number(r.referenceOverlap);
  number(r.normalVelocityBegin);
  number(r.normalVelocityEnd);
  appendNumber(line, r.end == EndCriterion::Unfinished ? CollisionRecord::nan : r.restitution());
  line += '\n';
}

void writeCollisionLog(const std::filesystem::path& file, std::span<const CollisionRecord> log) {
  AtomicFile out(file);
  out.stream() << collisionLogHeader;
  std::string line;
  for (const CollisionRecord& r : log) {
    line.clear();
    appendCollisionRow(line, r);
    out.stream() << line;
  }
  out.commit();
}

}  // namespace fracviz
