#pragma once
// Defs. 4-6: what a collision did, from the relative velocity at its contact point at t_e.
// Shared by the event-located World and the fixed-step PackingWorld.
#include "engine/contact/CollisionRecord.hpp"
#include "engine/core/ContactGeometry.hpp"

namespace fracviz {

// A relative speed counts as zero up to this fraction of |u_zeta(t_b)| (the outcome's tests below,
// and Def. 3's "the pair has stopped", ContactLifecycle.hpp).
constexpr double restTolerance = 1e-6;

// g, u, wi, wj: the pair at t_e (wj zero for a wall); radiusI: sphere i's radius (the torsion test's
// lever); normalVelocityBegin: u_zeta^lin at t_b, whose magnitude scales the tolerance (1e-6 of it).
Outcome classifyOutcome(EndCriterion criterion, const ContactGeometry& g, const RelativeVelocity& u, const Vec3& wi,
                        const Vec3& wj, double radiusI, double normalVelocityBegin);

}  // namespace fracviz
