#pragma once
// A streamed log in order of id from an engine that numbers collisions at their begin (World) and
// logs them at their end, out of order. A record waits in `held` until every lower id has ended:
// it is released once its id is below every collision still in progress. Only the records that
// ended while an older collision was still going wait, so `held` stays as small as the overlap of
// collisions in time, not the run's length. `held` is the engine's own log, so its checkpoint
// carries what waits without a format of its own.
#include "engine/contact/CollisionLog.hpp"
#include "engine/contact/CollisionSink.hpp"

namespace fracviz {

// Hands `sink`, in order of id, every record of `held` whose id is below `lowestOpen` (the lowest id
// in progress, or the next id to be given when none is), and removes them from `held`.
void releaseInIdOrder(CollisionLog& held, int lowestOpen, CollisionSink& sink);

// `record` just ended: straight to `sink` when nothing lower is held or in progress, else into
// `held` (kept sorted by id), then releases what it can.
void holdInIdOrder(CollisionLog& held, const CollisionRecord& record, int lowestOpen, CollisionSink& sink);

}  // namespace fracviz
