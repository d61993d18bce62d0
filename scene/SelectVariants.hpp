#pragma once
// Restricting a scene to the variants named on the command line.
#include "scene/Scene.hpp"

#include <string>
#include <vector>

namespace fracviz {

// The runs named in `names`, in the scene's order (repeats ignored); all runs if `names` is empty.
// An unknown name is a SceneError listing the scene's variants.
SceneSpec selectVariants(SceneSpec scene, const std::vector<std::string>& names);

}  // namespace fracviz
