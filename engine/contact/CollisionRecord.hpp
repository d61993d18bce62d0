#pragma once
// One line of the collision log: what a collision did between its begin and its end.
#include <limits>
#include <string_view>

namespace fracviz {

enum class EndCriterion {
  OverlapClosed,  // eq24: the overlap returned to zero while R > 0 (Def. 2, first case)
  ForceVanished,  // eq25: R returned to zero while the overlap is positive (Def. 2, second case)
  ForceDecayed,   // eq26: R -> 0+ below the documented threshold (Def. 3)
  Unfinished,     // still in collision when the run ended
};

// Outcome at t_e (Defs. 4-6), from the relative velocity at the contact point.
enum class Outcome { Rebound, Torsion, Sliding, Rolling, Stick, Adhesion, Unfinished };

std::string_view toString(EndCriterion c);
std::string_view toString(Outcome o);

struct CollisionRecord {
  static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  int id = 0;
  bool withWall = false;
  int first = 0;   // sphere id of i
  int second = 0;  // sphere id of j, or wall id
  double beginTime = nan;     // t_b (Def. 1)
  double endTime = nan;       // t_e (Def. 2/3)
  double collisionalTime() const { return endTime - beginTime; }
  EndCriterion end = EndCriterion::Unfinished;
  Outcome outcome = Outcome::Unfinished;
  bool deformed = false;      // Def. 5: ended with the overlap still positive
  double referenceOverlap = 0;  // overlap the collision started from (re-contact rule)
  int clusterSize = 2;          // bodies in its cluster of simultaneous collisions at t_b (CollisionContext)
  double peakForce = 0;
  double minForce = 0;        // most negative raw force seen (< 0: the law turned attractive)
  double peakOverlap = 0;
  // The overlap passed the smaller radius of the two (a wall's partner: its radius): the contact
  // plane then lies beyond that sphere's centre, and its branch vector points the wrong way.
  bool beyondRadius = false;
  double residualOverlap = nan;  // geometric overlap at t_e
  double normalVelocityBegin = nan;  // u_zeta^lin at t_b (> 0 approaching)
  double normalVelocityEnd = nan;    // u_zeta^lin at t_e
  double restitution() const { return 0.0 - normalVelocityEnd / normalVelocityBegin; }  // 0, not -0, for a stick
};

}  // namespace fracviz
