#pragma once
// A contact's friction parameters from their JSON object (docs/scenes.md, "friction"): the scene
// loader's, and pair_style fractional's `friction` keywords (lammps/), checked the same way.
#include "engine/friction/Friction.hpp"
#include "scene/JsonReader.hpp"

namespace fracviz {

// Throws the reader's error, naming the key's path, for a missing, unknown or out-of-range value.
FrictionParameters parseFriction(JsonReader r);

}  // namespace fracviz
