#include "app/OutputEstimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace fracviz {

namespace {

// Bytes measured on this project's outputs (scenes/box3d.json, scenes/five_particle.json):
// a particles_/contacts_ .vtp pair costs about 7 kB plus 200 B per sphere (zlib-compressed XML);
// run.h5 about 70 B per sphere and frame (compressed); particles.csv 190 B per sphere and frame;
// timeseries.csv 100 B per traced pair and frame. Rounded up.
constexpr double vtkPerFrame = 8e3, vtkPerSphere = 250, hdf5PerSphere = 80, particlesPerSphere = 200,
                 tracePerPair = 110;
constexpr double defaultLimit = 20e9;
// The event engine also writes a frame at every collision begin and end (output.events), whose
// number no scene states in advance: they are counted at the rate of events measured on a crowd of
// 256 spheres colliding from the start (tests/safety/test_output_size.cpp), 0.0016 per sphere and
// step, rounded up. Sparser scenes write fewer; packings, denser, run on the packing engine,
// which writes no event frames.
constexpr double eventFramesPerSphereStep = 0.002;

}  // namespace

std::string bytesText(double bytes) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB"};
  int u = 0;
  while (bytes >= 1000 && u < 5) {
    bytes /= 1000;
    ++u;
  }
  char text[32];
  std::snprintf(text, sizeof text, bytes < 10 && u > 0 ? "%.1f %s" : "%.0f %s", bytes, units[u]);
  return text;
}

OutputEstimate estimateOutput(const SceneSpec& scene, bool checkpoints) {
  OutputEstimate total;
  double largest = -1;
  for (const RunSpec& run : scene.runs) {
    const double n = static_cast<double>(run.spheres.size());
    const double steps = run.duration / run.settings.timeStep;
    const double regular = 2 + (run.everyTime > 0 ? run.duration / run.everyTime : steps / run.every);
    const double events = run.eventFrames && run.engine == EngineKind::Event ? eventFramesPerSphereStep * n * steps : 0;
    const double frames = regular + events;
    const double vtk = run.vtk ? frames * (vtkPerFrame + vtkPerSphere * n) : 0;
    const double hdf5 = run.hdf5 ? frames * hdf5PerSphere * n : 0;
    const double csv = frames * (tracePerPair * static_cast<double>(run.trace.size()) +
                                 (run.particleSeries ? particlesPerSphere * n : 0));
    const double bytes = vtk + hdf5 + csv;
    total.bytes += bytes;
    total.frames += frames;
    if (checkpoints) total.rebuilt = std::max(total.rebuilt, hdf5);
    if (bytes > largest) {
      largest = bytes;
      char count[128];
      if (events > 0)
        std::snprintf(count, sizeof count, "%.3g frames (%.3g at collision events: output.events false leaves them out)",
                      frames, events);
      else
        std::snprintf(count, sizeof count, "%.3g frames", frames);
      total.largest = run.name + ": " + count + " of " + std::to_string(run.spheres.size()) +
                      " spheres, VTK frames " + bytesText(vtk) + ", run.h5 " + bytesText(hdf5) + ", CSV " +
                      bytesText(csv);
    }
  }
  total.bytes += total.rebuilt;
  return total;
}

double outputLimit(const std::filesystem::path& outputDir) {
  // The nearest existing ancestor tells the filesystem the directory will be on.
  std::error_code ec;
  std::filesystem::path probe = std::filesystem::absolute(outputDir, ec);
  while (!probe.empty() && !std::filesystem::exists(probe, ec) && probe != probe.parent_path()) probe = probe.parent_path();
  const auto space = std::filesystem::space(probe, ec);
  // A filesystem of no capacity (/proc, /sys) holds no files at all: creating the folder will say so.
  if (ec || space.capacity == 0) return defaultLimit;
  return std::min(defaultLimit, static_cast<double>(space.available));
}

}  // namespace fracviz
