#include "engine/RecordArchive.hpp"

#include <cstdint>

namespace fracviz {

void putRecord(StateWriter& out, const CollisionRecord& r) {
  out.putInt(r.id);
  out.putBool(r.withWall);
  out.putInt(r.first);
  out.putInt(r.second);
  for (double v : {r.beginTime, r.endTime}) out.putDouble(v);
  out.putInt(static_cast<int>(r.end));
  out.putInt(static_cast<int>(r.outcome));
  out.putBool(r.deformed);
  out.putDouble(r.referenceOverlap);
  out.putInt(r.clusterSize);
  for (double v : {r.peakForce, r.minForce, r.peakOverlap, r.residualOverlap, r.normalVelocityBegin, r.normalVelocityEnd})
    out.putDouble(v);
}

CollisionRecord getRecord(StateReader& in) {
  CollisionRecord r;
  r.id = in.getInt(1, INT32_MAX, "a collision id");
  r.withWall = in.getBool();
  r.first = static_cast<int>(in.getInt());
  r.second = static_cast<int>(in.getInt());
  r.beginTime = in.getDouble();
  r.endTime = in.getDouble();
  r.end = static_cast<EndCriterion>(in.getInt(0, static_cast<int>(EndCriterion::Unfinished), "an end criterion"));
  r.outcome = static_cast<Outcome>(in.getInt(0, static_cast<int>(Outcome::Unfinished), "an outcome"));
  r.deformed = in.getBool();
  r.referenceOverlap = in.getDouble();
  r.clusterSize = in.getInt(2, INT32_MAX, "a cluster size");
  for (double* v : {&r.peakForce, &r.minForce, &r.peakOverlap, &r.residualOverlap, &r.normalVelocityBegin,
                    &r.normalVelocityEnd})
    *v = in.getDouble();
  return r;
}

}  // namespace fracviz
