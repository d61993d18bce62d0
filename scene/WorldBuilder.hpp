#pragma once
// A RunSpec turned into the engine it names (RunSpec::engine), ready for observeCommits / step / finish.
#include "engine/packing/PackingWorld.hpp"
#include "engine/world/World.hpp"
#include "scene/Scene.hpp"

#include <memory>

namespace fracviz {

// Throws std::invalid_argument if the engine rejects the configuration (e.g. overlaps at t = 0).
// threads: the packing engine's thread count (0: OpenMP's default, OMP_NUM_THREADS); World has one.
std::unique_ptr<Simulation> buildSimulation(const RunSpec& run, int threads = 0);
std::unique_ptr<World> buildWorld(const RunSpec& run);  // the event engine, whatever run.engine says
std::unique_ptr<PackingWorld> buildPackingWorld(const RunSpec& run, int threads);  // the packing engine, whatever run.engine says
PackingSettings packingSettings(const RunSpec& run, int threads);

}  // namespace fracviz
