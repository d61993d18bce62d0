#pragma once
// A RunSpec turned into the engine's World, ready for setObserver / advanceTo / finish.
#include "engine/World.hpp"
#include "scene/Scene.hpp"

#include <memory>

namespace fracviz {

// Throws std::invalid_argument if the engine rejects the configuration (e.g. overlaps at t = 0).
std::unique_ptr<World> buildWorld(const RunSpec& run);

}  // namespace fracviz
