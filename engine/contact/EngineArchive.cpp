#include "engine/contact/EngineArchive.hpp"

#include <string>

namespace fracviz {

void putHeader(StateWriter& out, std::uint32_t tag, std::int64_t format, std::size_t spheres, std::size_t walls) {
  out.putTag(tag);
  out.putInt(format);
  out.putSize(spheres);
  out.putSize(walls);
}

void expectHeader(StateReader& in, std::uint32_t tag, const char* what, std::int64_t format, std::size_t spheres,
                  std::size_t walls) {
  in.expectTag(tag, what);
  if (in.getInt() != format) throw StateArchiveError("the engine state was saved in another format");
  // The scene's counts, compared below, not lengths of what follows (a wall saves nothing of its own).
  const std::uintmax_t n = in.getCount(), w = in.getCount();
  if (n != spheres || w != walls)
    throw StateArchiveError("the engine state holds " + std::to_string(n) + " spheres and " + std::to_string(w) +
                            " walls; this scene has " + std::to_string(spheres) + " and " + std::to_string(walls));
}

Eigen::Matrix3Xd getSphereMatrix(StateReader& in, std::size_t spheres) {
  Eigen::Matrix3Xd m = in.getMatrix();
  if (m.cols() != static_cast<Eigen::Index>(spheres))
    throw StateArchiveError("the engine state's motion has the wrong number of spheres");
  return m;
}

void putRecord(StateWriter& out, const CollisionRecord& r) {
  out.putInt(r.id);
  out.putBool(r.withWall);
  out.putInt(r.first);
  out.putInt(r.second);
  for (double v : {r.beginTime, r.endTime}) out.putDouble(v);
  out.putInt(static_cast<int>(r.end));
  out.putInt(static_cast<int>(r.outcome));
  out.putBool(r.deformed);
  out.putBool(r.beyondRadius);
  out.putDouble(r.referenceOverlap);
  out.putInt(r.clusterSize);
  for (double v : {r.peakForce, r.minForce, r.peakOverlap, r.residualOverlap, r.normalVelocityBegin, r.normalVelocityEnd})
    out.putDouble(v);
}

void putFriction(StateWriter& out, FrictionState state, const ContactFrame& frame, const Vec3& force, double required) {
  out.putInt(static_cast<int>(state));
  for (const Vec3* v : {&frame.xi, &frame.eta, &frame.zeta, &force}) out.putVector(*v);
  out.putDouble(required);
}

void getFriction(StateReader& in, FrictionState& state, ContactFrame& frame, Vec3& force, double& required) {
  state = static_cast<FrictionState>(in.getInt(0, static_cast<int>(FrictionState::Sliding), "a friction state"));
  for (Vec3* v : {&frame.xi, &frame.eta, &frame.zeta, &force}) *v = in.getVector();
  required = in.getDouble();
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
  r.beyondRadius = in.getBool();
  r.referenceOverlap = in.getDouble();
  r.clusterSize = in.getInt(2, INT32_MAX, "a cluster size");
  for (double* v : {&r.peakForce, &r.minForce, &r.peakOverlap, &r.residualOverlap, &r.normalVelocityBegin,
                    &r.normalVelocityEnd})
    *v = in.getDouble();
  return r;
}

}  // namespace fracviz
