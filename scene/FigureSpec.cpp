#include "scene/FigureSpec.hpp"

#include "scene/JsonReader.hpp"
#include "scene/Scene.hpp"

#include <algorithm>
#include <set>

namespace fracviz {

namespace {

// What each figure needs from the runs it is drawn from (docs/figures.md).
struct Needs {
  std::string name;
  int variants;           // how many: -1 any number >= 1, 0 none (a column study)
  bool trace = false;     // output.trace: the pair's overlap, velocity and force (timeseries.csv)
  bool fractional = false;// the fractional law (its conversion degree a groups the curves)
  bool particles = false; // output.particles: particles.csv
  bool column = false;    // a column study's energy_lost.csv
  bool hdf5 = false;      // output.hdf5: run.h5
};

const std::vector<Needs>& catalogue() {
  static const std::vector<Needs> needs{
      {"fig2_fractional_alpha", -1, true, true, false, false},
      {"fig3_maps", -1, true, true, false, false},
      {"fig4_laws", -1, true, false, false, false},
      {"fig5_column", 0, false, false, false, true},
      {"fig6_trajectories", 2, false, false, true, false},
      {"fig7_velocities", 2, false, false, true, false},
      {"fig8_timeline", 2, false, false, false, false},
      // The standard plots of any run scene.
      {"energy", -1, false, false, false, false, true},
      {"contacts", -1, false, false, false, false},
      {"collision_rate", -1, false, false, false, false},
  };
  return needs;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace

const std::vector<std::string>& figureNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& n : catalogue()) out.push_back(n.name);
    return out;
  }();
  return names;
}

std::vector<FigureSpec> parseFigures(JsonReader list, const SceneSpec& scene) {
  std::vector<FigureSpec> figures;
  std::set<std::string> seen;
  for (JsonReader item : list.elements()) {
    item.expectObject();
    FigureSpec figure;
    const JsonReader nameReader = item.required("name");
    figure.name = nameReader.string();
    const auto need = std::find_if(catalogue().begin(), catalogue().end(),
                                   [&](const Needs& n) { return n.name == figure.name; });
    if (need == catalogue().end()) nameReader.fail("must be one of " + joined(figureNames()));
    if (!seen.insert(figure.name).second) nameReader.fail("is listed twice (each figure once)");

    if (need->column != scene.column.has_value())
      nameReader.failWith(need->column ? "\"" + figure.name + "\" is drawn from a column study (\"study\": \"column\")"
                                       : "\"" + figure.name + "\" needs runs; a column study draws only fig5_column");

    const auto variantsReader = item.optional("variants");
    if (need->variants == 0 && variantsReader) variantsReader->failWith("a column study's figure takes no variants");
    if (need->variants != 0) {
      if (!variantsReader) item.required("variants");  // throws: required key is missing
      for (const JsonReader& v : variantsReader->elements()) {
        const std::string name = v.string();
        const auto run = std::find_if(scene.runs.begin(), scene.runs.end(), [&](const RunSpec& r) { return r.name == name; });
        if (run == scene.runs.end()) v.fail("must name a variant of this scene");
        if (std::count(figure.variants.begin(), figure.variants.end(), name)) v.fail("is listed twice");
        if (need->trace && run->trace.empty())
          v.failWith("variant \"" + name + "\" traces no pair, and " + figure.name +
                     " shows a pair's overlap, velocity and force: set \"output.trace\"");
        if (need->fractional && run->resolved["laws"]["spheres"].value("type", "") != "fractional")
          v.failWith("variant \"" + name + "\" does not use the fractional law, and " + figure.name +
                     " groups its curves by the conversion degree a");
        if (need->particles && !run->particleSeries)
          v.failWith("variant \"" + name + "\" writes no particles.csv, and " + figure.name +
                     " draws the particles' paths and velocities: set \"output.particles\": true");
        if (need->hdf5 && !run->hdf5)
          v.failWith("variant \"" + name + "\" writes no run.h5, and " + figure.name +
                     " reads the energies from it: leave \"output.hdf5\" true");
        figure.variants.push_back(name);
      }
      const auto count = static_cast<int>(figure.variants.size());
      if (need->variants > 0 && count != need->variants)
        variantsReader->fail(figure.name + " compares exactly " + std::to_string(need->variants) + " variants");
      if (count == 0) variantsReader->fail("expected at least one variant");
    }

    if (const auto labels = item.optional("labels")) {
      for (const JsonReader& l : labels->elements()) figure.labels.push_back(l.string());
      if (figure.labels.size() != figure.variants.size())
        labels->fail("expected one label per variant (" + std::to_string(figure.variants.size()) + ")");
    }
    const auto particle = item.optional("particle");
    if (particle && figure.name != "fig7_velocities") particle->failWith("only fig7_velocities shows one particle");
    if (particle) figure.particle = particle->integer();
    if (figure.name == "fig7_velocities")
      for (const std::string& name : figure.variants) {
        const auto& run = *std::find_if(scene.runs.begin(), scene.runs.end(), [&](const RunSpec& r) { return r.name == name; });
        if (std::none_of(run.spheres.begin(), run.spheres.end(), [&](const Sphere& s) { return s.id == figure.particle; })) {
          const std::string message = "variant \"" + name + "\" has no particle " + std::to_string(figure.particle);
          if (particle) particle->failWith(message);
          item.failWith(message + " (fig7_velocities shows particle 1 unless \"particle\" says otherwise)");
        }
      }
    if (const auto width = item.optional("width")) {
      figure.width = width->integer();
      if (figure.width < 320 || figure.width > 8192) width->fail("must be a number of pixels in 320..8192");
    }
    if (const auto height = item.optional("height")) {
      figure.height = height->integer();
      if (figure.height < 240 || figure.height > 8192) height->fail("must be a number of pixels in 240..8192");
    }
    item.finish();
    figures.push_back(std::move(figure));
  }
  return figures;
}

}  // namespace fracviz
