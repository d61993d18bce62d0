#pragma once
// The life of a collision, as both engines live it: admission of bodies touching at t = 0, the
// applied force (eq31's clip), Def. 3's decay end (eq26), the peaks it records, how it closes its
// record (Defs. 2-3) and what it leaves for a re-contact. The engines keep the integration, the
// contact search and the storage, and call these on their own layout; each rule is written here once.
#include "engine/contact/CollisionOutcome.hpp"
#include "engine/contact/CollisionRecord.hpp"
#include "engine/core/Body.hpp"

#include <algorithm>
#include <string>

namespace fracviz {

// Throws std::invalid_argument: `what overlap by ... m at t = ... (touching allows ... m)`.
[[noreturn]] void refuseOverlap(const std::string& what, double overlap, double touch, double t);

// Bodies touching at t = 0 start from their overlap, up to `tolerance` times the smaller radius of
// the two; a deeper one is an error naming them (what(): "spheres 1 and 2"). Returns the overlap
// the pair starts from: 0 if apart. A template, as an engine calls it for every pair it builds.
template <class What>
double admitTouching(double overlap, double smallerRadius, double tolerance, double t, const What& what) {
  if (overlap <= 0) return 0;
  const double touch = tolerance * smallerRadius;
  if (overlap > touch) refuseOverlap(what(), overlap, touch, t);
  return overlap;
}

// eq31: R clipped to max(0, R) unless the law allows tension, for a collision whose overlap is
// positive; appliedForce for any overlap (none for a negative one).
inline double clippedForce(bool tension, double raw) { return tension ? raw : std::max(raw, 0.0); }
inline double appliedForce(bool tension, double overlap, double raw) {
  return overlap < 0 ? 0 : clippedForce(tension, raw);
}

// eq26 (Def. 3): R -> 0+ below `threshold` times the collision's peak without crossing zero, and
// still falling (the next step, extrapolated, stays above zero), with the pair no longer closing in:
// its normal velocity `rate` at most restTolerance of the one at t_b. A force that fades while the
// pair still approaches (1 < a < 2) does not end the collision. At a = 1 (R = c zeta') the pair is
// then still approaching at up to that tolerance; the engine stops it (stopApproach), else it would
// close in without a force and begin a second collision at once.
inline bool forceDecayed(double raw, double previousRaw, double peakForce, double threshold, double rate,
                         double rateAtBegin) {
  return raw > 0 && raw < threshold * peakForce && 2 * raw - previousRaw > 0 &&
         rate <= restTolerance * std::abs(rateAtBegin);
}

// Stops the pair's remaining approach `rate` (> 0) along the normal n (from i to j) at a Def. 3 end,
// by equal and opposite impulses on the two velocities: what the law's tail would have done over
// the rest of time. j < 0: a wall (massJ unused).
// approachImpulse: that impulse on i (massJ 0: a wall), zero unless rate > 0.
inline Vec3 approachImpulse(const Vec3& n, double rate, double massI, double massJ) {
  if (!(rate > 0)) return Vec3::Zero();
  const double effectiveMass = massJ == 0 ? massI : massI * massJ / (massI + massJ);
  return -rate * effectiveMass * n;
}
inline void stopApproach(Eigen::Matrix3Xd& velocity, Eigen::Index i, Eigen::Index j, const Vec3& n, double rate,
                         double massI, double massJ) {
  if (!(rate > 0)) return;
  const Vec3 impulse = approachImpulse(n, rate, massI, j < 0 ? 0.0 : massJ);
  velocity.col(i) += impulse / massI;
  if (j >= 0) velocity.col(j) -= impulse / massJ;
}

// A Def. 3 end with the pair still closing in (within restTolerance): the engine stops it.
inline bool stillClosing(const CollisionRecord& r) {
  return r.end == EndCriterion::ForceDecayed && r.normalVelocityEnd > 0;
}

// The peaks a collision's record keeps at each committed point: the applied force, the most
// negative raw force and the geometric overlap. minForce starts at 0 and is read only when raw < 0,
// so an engine may keep it apart from the data every step touches (the packing engine does: a read
// of it at every step cost a cache miss per contact).
inline void trackPeaks(double& peakForce, double& minForce, double& peakOverlap, double applied, double raw,
                       double overlap) {
  peakForce = std::max(peakForce, applied);
  if (raw < 0 && raw < minForce) minForce = raw;
  peakOverlap = std::max(peakOverlap, overlap);
}

// A collision ends at endTime by `why` (Def. 2: eq24, eq25; Def. 3: eq26): the record's end, with
// the geometric overlap and the normal rate there. Def. 5: an end by the force leaves it deformed.
// The caller adds the outcome (Defs. 4-6, engine/contact/CollisionOutcome.hpp).
inline void closeRecord(CollisionRecord& r, EndCriterion why, double endTime, double overlap, double rate) {
  r.endTime = std::max(endTime, r.beginTime);
  r.end = why;
  r.deformed = why == EndCriterion::ForceVanished || why == EndCriterion::ForceDecayed;
  r.residualOverlap = overlap;
  r.normalVelocityEnd = rate;
}

// A collision still going when the run ends: its record as far as it got.
inline void closeUnfinished(CollisionRecord& r, double overlap, double rate) {
  r.end = EndCriterion::Unfinished;
  r.outcome = Outcome::Unfinished;
  r.residualOverlap = overlap;
  r.normalVelocityEnd = rate;
}

// The re-contact rule (docs/physics.md): a collision that ends with the pair overlapping leaves that
// overlap, and the pair's next collision begins past it (Def. 1); 0: the pair is free.
inline double residualAfter(double overlap) { return overlap > 0 ? overlap : 0; }

}  // namespace fracviz
