#include "engine/contact/CollisionOutcome.hpp"

#include <cmath>

namespace fracviz {

Outcome classifyOutcome(EndCriterion criterion, const ContactGeometry& g, const RelativeVelocity& u, const Vec3& wi,
                        const Vec3& wj, double radiusI, double normalVelocityBegin) {
  if (criterion == EndCriterion::ForceDecayed) return Outcome::Adhesion;  // Def. 6
  const double tolerance = restTolerance * std::abs(normalVelocityBegin);
  const Vec3& n = g.normal;
  if (std::abs(u.normal) > tolerance && u.normal * normalVelocityBegin < 0) return Outcome::Rebound;
  if (std::abs((wi - wj).dot(n)) * radiusI > tolerance) return Outcome::Torsion;
  if ((u.linear - u.linear.dot(n) * n).norm() > tolerance) return Outcome::Sliding;
  if ((u.rotational - u.rotational.dot(n) * n).norm() > tolerance) return Outcome::Rolling;
  return Outcome::Stick;
}

}  // namespace fracviz
