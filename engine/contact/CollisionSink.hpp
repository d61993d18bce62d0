#pragma once
// Where an engine hands each finished collision's record when the run streams its log
// (Simulation::streamCollisions): the outputs write it as it comes, so a long run's memory does not
// grow with the collisions it has logged. The engine knows nothing of what the sink does with it.
#include "engine/contact/CollisionRecord.hpp"

namespace fracviz {

class CollisionSink {
 public:
  virtual ~CollisionSink() = default;
  // Once per collision, in order of id: the ended ones as they end (World holds back a record until
  // every lower id has ended), the unfinished ones in Simulation::finish().
  virtual void ended(const CollisionRecord& record) = 0;
};

}  // namespace fracviz
