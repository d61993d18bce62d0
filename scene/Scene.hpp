#pragma once
// A validated scene as plain data: one RunSpec per variant (or a single run named "base").
#include "engine/core/Body.hpp"
#include "engine/world/World.hpp"
#include "scene/ColumnStudy.hpp"
#include "scene/FigureSpec.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fracviz {

// Which engine steps the run ("engine.type"): World, the paper's steps with every collision event
// located system-wide (Defs. 1-3), or PackingWorld, fixed steps for dense packings with each event
// located per contact (engine/packing/PackingWorld.hpp; no friction, no checkpoints yet).
enum class EngineKind { Event, Packing };

// The VTK XML type of the frames ("output.vtkFormat", --vtk-format): polydata (.vtp) or an
// unstructured grid (.vtu: vertex cells for the spheres, line cells for the contacts), the same
// arrays in both.
enum class VtkFormat { PolyData, UnstructuredGrid };

struct RunSpec {
  std::string name;         // the variant's name, "base" for a scene without variants
  std::string description;  // the variant's description (the scene's for "base")
  std::vector<Sphere> spheres;
  std::vector<Wall> walls;
  MotionState initial;      // t = 0
  Interactions laws;        // laws.walls is laws.spheres unless the scene sets "laws.walls"
  WorldSettings settings;
  EngineKind engine = EngineKind::Event;
  double skin = 0;          // engine.skin (packing): the neighbour list's skin in m; 0: a tenth of the smallest diameter
  double duration = 0;
  // collision.overlapBeyondRadius: "error" stops the run (exit 1) at the first collision whose overlap
  // passes a radius; "warn" (default) says so once per pair and counts them in summary.json.
  bool overlapBeyondRadiusFails = false;
  // Without an "output" block: about this many frames at uniform simulated time, no event frames.
  static constexpr int defaultFrameCount = 200;
  int every = 1;                             // output.every: a frame every N steps
  double everyTime = 0;                      // output.everyTime: a frame every T seconds instead (0: not given)
  bool eventFrames = true;                   // output.events: a frame at every collision begin and end
  bool vtk = true;                           // output.vtk: frames/*.vtp (or .vtu) and *.pvd
  VtkFormat vtkFormat = VtkFormat::PolyData;  // output.vtkFormat: "vtp" or "vtu"
  bool hdf5 = true;                          // output.hdf5: run.h5
  int flushEvery = 100;                      // output.flushEvery: frames between flushes of run.h5
  std::vector<std::pair<int, int>> trace;    // output.trace, as particle ids
  bool particleSeries = false;               // output.particles: particles.csv (every sphere, every frame)
  bool summaryCollisions = true;             // output.summaryCollisions: false lists counts, not every collision, in summary.json
  std::vector<std::pair<int, int>> localFrames;  // output.localFrame: w of the first in the frame of their contact
  nlohmann::json resolved;  // the scene with this variant's patch applied, without "variants" (runScene takes its
                            // "particles" out once written, unless a figure reads them)
};

struct SceneSpec {
  std::string name;
  std::string description;
  std::vector<RunSpec> runs;  // in the order of the scene's "variants"
  std::optional<ColumnStudySpec> column;  // a column study (`"study": "column"`) instead of runs
  std::vector<FigureSpec> figures;        // the paper's figures drawn from the results ("figures")
};

}  // namespace fracviz
