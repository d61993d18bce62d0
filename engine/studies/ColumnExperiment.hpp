#pragma once
// The column of Fig. 5: np spheres stacked with zero gaps on a bottom plate, all moving towards it,
// no gravity. Measures the energy lost (eq48) after every contact has ended.
#include "engine/laws/NormalLaw.hpp"

#include <cstddef>
#include <functional>
#include <memory>

namespace fracviz {

struct ColumnSetup {
  int count = 1;            // np
  double radius = 0.0015;
  double mass = 1.41e-5;
  double speed = 0.5;       // towards the plate
  double timeStep = 2e-6;   // soft-sphere laws
  double maxTime = 1.0;     // a run that has not settled by then is reported as not settled
};

struct ColumnOutcome {
  double energyLost = 0;        // eq48: 1 - sum m v^2 / sum m v0^2, once settled
  double settleTime = 0;        // when the last contact ended and nothing approached any more
  std::size_t collisions = 0;   // collisions (soft) or binary collision events (event-driven)
  int largestCluster = 0;       // most bodies in one cluster of simultaneous collisions (soft)
  bool settled = false;
  bool stopped = false;         // `stop` said so before it settled: the other numbers are where it stood
};

// Asked between steps (soft) or every few thousand collisions (hard): true ends the column there.
// A column of a thousand spheres takes a minute, and a caller (Ctrl-C) cannot wait for its end.
using StopRequest = std::function<bool()>;

// Soft spheres: the engine's World with the given normal laws. Settled means: no collision going
// on, no sphere moving towards its neighbour or the plate, so none can begin again.
ColumnOutcome runColumn(const ColumnSetup& setup, std::shared_ptr<const NormalLaw> spheres,
                        std::shared_ptr<const NormalLaw> plate, const StopRequest& stop = {});

// Hard spheres: the event-driven line, e = 1 below `elasticBelow` (collapse cut-off).
ColumnOutcome runColumnEventDriven(const ColumnSetup& setup, double restitution, double plateRestitution,
                                   double elasticBelow, const StopRequest& stop = {});

}  // namespace fracviz
