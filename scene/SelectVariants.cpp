#include "scene/SelectVariants.hpp"

#include "scene/JsonReader.hpp"

#include <algorithm>

namespace fracviz {

SceneSpec selectVariants(SceneSpec scene, const std::vector<std::string>& names) {
  if (names.empty()) return scene;
  for (const std::string& name : names) {
    const bool found = std::any_of(scene.runs.begin(), scene.runs.end(),
                                   [&](const RunSpec& run) { return run.name == name; });
    if (found) continue;
    std::string list;
    for (const RunSpec& run : scene.runs) list += (list.empty() ? "" : ", ") + run.name;
    throw SceneError("unknown variant \"" + name + "\" (scene " + scene.name + " has: " + list + ")");
  }
  std::vector<RunSpec> kept;
  for (RunSpec& run : scene.runs)
    if (std::find(names.begin(), names.end(), run.name) != names.end()) kept.push_back(std::move(run));
  scene.runs = std::move(kept);
  return scene;
}

}  // namespace fracviz
