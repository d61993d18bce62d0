#include "scene/WorldBuilder.hpp"

namespace fracviz {

std::unique_ptr<World> buildWorld(const RunSpec& run) {
  return std::make_unique<World>(run.spheres, run.walls, run.initial, run.laws, run.settings);
}

PackingSettings packingSettings(const RunSpec& run, int threads) {
  PackingSettings s;
  s.timeStep = run.settings.timeStep;
  s.gravity = run.settings.gravity;
  s.skin = run.skin;
  s.threads = threads;
  s.decayThreshold = run.settings.decayThreshold;
  s.touchTolerance = run.settings.touchTolerance;
  return s;
}

std::unique_ptr<PackingWorld> buildPackingWorld(const RunSpec& run, int threads) {
  return std::make_unique<PackingWorld>(run.spheres, run.walls, run.initial, run.laws, packingSettings(run, threads));
}

std::unique_ptr<Simulation> buildSimulation(const RunSpec& run, int threads) {
  if (run.engine == EngineKind::Packing) return buildPackingWorld(run, threads);
  return buildWorld(run);
}

}  // namespace fracviz
