#pragma once
// Whether a scene's time step resolves its collisions (docs/scenes.md, "Time step"): for each run,
// the lightest sphere pair and the lightest sphere on a wall collide head-on in a trial world at
// the scene's law and a twentieth of its step; a collision that ends within 10 steps of the scene
// (t_c < 10 dt) is resolved by fewer than 10 steps, and gets a warning naming both numbers.
#include "scene/Scene.hpp"

#include <string>
#include <vector>

namespace fracviz {

// One line per run whose step is too coarse: "variant a=0.3: time.step 2e-05 s is more than 1/10 of
// the collisional time 1.2e-04 s of its lightest pair (m_eff = 7.1e-06 kg at 0.5 m/s)".
std::vector<std::string> timeStepWarnings(const SceneSpec& scene);

}  // namespace fracviz
