#pragma once
// The paper's 1D two-particle problem for the tests: the engine's head-on experiment.
#include "engine/studies/HeadOnCollision.hpp"

namespace fracviz::testing {

using TwoBody = HeadOn;

inline std::unique_ptr<World> makeTwoBody(const TwoBody& p, std::shared_ptr<const NormalLaw> law) {
  return headOnWorld(p, std::move(law));
}

// Runs until the first collision has ended (or `maxTime`), returns its record (unfinished, with no
// begin, if the bodies have not touched by then). Any engine with step(), time(), log() and
// finish(): World, PackingWorld.
template <class Engine>
CollisionRecord firstCollision(Engine& w, double maxTime) {
  while (w.log().empty() && w.time() < maxTime) w.step();
  if (w.log().empty()) w.finish();
  if (w.log().empty()) return CollisionRecord{};  // no collision began: unfinished, as collideHeadOn's
  return w.log().front();
}

}  // namespace fracviz::testing
