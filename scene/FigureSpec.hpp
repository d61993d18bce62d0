#pragma once
// The paper's figures (and the standard plots) a scene asks for (docs/figures.md): which figure, drawn from which variants'
// results. Validated with the scene, so a figure that needs data the scene does not produce is a
// scene error before anything runs.
#include <string>
#include <vector>

namespace fracviz {

struct SceneSpec;
class JsonReader;

struct FigureSpec {
  std::string name;                   // one of figureNames()
  std::vector<std::string> variants;  // the runs it is drawn from, in the scene's order of mention
  std::vector<std::string> labels;    // legend labels, one per variant (default: the variant names)
  int particle = 1;                   // fig7_velocities: the particle whose velocities are shown
  int width = 1600, height = 1000;    // pixels
};

// fig2_fractional_alpha, fig3_maps, fig4_laws, fig5_column, fig6_trajectories, fig7_velocities,
// fig8_timeline, and the standard plots energy, contacts, collision_rate.
const std::vector<std::string>& figureNames();

// Reads the scene's "figures" array against the already validated scene (its runs, or its column
// study). Throws SceneError naming the JSON path.
std::vector<FigureSpec> parseFigures(JsonReader list, const SceneSpec& scene);

}  // namespace fracviz
