#include "scene/WorldBuilder.hpp"

namespace fracviz {

std::unique_ptr<World> buildWorld(const RunSpec& run) {
  return std::make_unique<World>(run.spheres, run.walls, run.initial, run.laws, run.settings);
}

}  // namespace fracviz
