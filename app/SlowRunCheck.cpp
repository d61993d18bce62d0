#include "app/SlowRunCheck.hpp"

#include "scene/WorldBuilder.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

namespace fracviz {

namespace {
constexpr double firstPaceProbe = 2.0, lastPaceProbe = 20.0, slowRunLimitSeconds = 60.0;  // wall seconds
constexpr double packingProbeSeconds = 0.2;
}  // namespace

double projectedSeconds(const RunPace& pace) {
  const double done = pace.simulatedTo - pace.simulatedFrom;
  if (!(done > 0)) return std::numeric_limits<double>::infinity();
  return pace.wallSeconds * (pace.duration - pace.simulatedTo) / done;
}

std::string durationText(double seconds) {
  char text[48];
  if (!std::isfinite(seconds)) return "longer than can be told (no simulated time passed yet)";
  if (seconds < 90) std::snprintf(text, sizeof text, "%.2g s", seconds);
  else if (seconds < 5400) std::snprintf(text, sizeof text, "%.2g min", seconds / 60);
  else if (seconds < 2 * 86400) std::snprintf(text, sizeof text, "%.2g h", seconds / 3600);
  else std::snprintf(text, sizeof text, "%.2g days", seconds / 86400);
  return text;
}

std::optional<std::string> slowRunWarning(const std::string& variantName, const RunPace& pace, double limitSeconds,
                                          std::optional<double> packingSeconds, const std::string& packingRefusal) {
  const double left = projectedSeconds(pace);
  if (!(left > limitSeconds)) return std::nullopt;
  char reached[96];
  std::snprintf(reached, sizeof reached, "t = %.3g of %.3g s", pace.simulatedTo, pace.duration);
  std::string text = "variant " + variantName + ": the event engine will take about " + durationText(left) +
                     " more at the pace of its first " + durationText(pace.wallSeconds) + " (" + reached +
                     "); every collision begin and end splits the step for every sphere, so its cost grows with "
                     "their number. ";
  if (packingSeconds)
    text += "The packing engine (\"engine\": {\"type\": \"packing\"}: fixed steps, each collision located from its "
            "pair's own motion) would take about " + durationText(*packingSeconds) +
            " (docs/scenes.md, \"The packing engine\")";
  else
    text += "The packing engine cannot run this scene: " + packingRefusal;
  return text;
}

std::optional<double> packingEstimate(const RunSpec& run, double from, double budgetSeconds, int threads,
                                      std::string& refusal) {
  if (!run.localFrames.empty()) {  // as the scene loader says of a packing scene that asks for it
    refusal = "its output.localFrame is not written by the packing engine";
    return std::nullopt;
  }
  std::unique_ptr<Simulation> world;
  try {
    world = buildPackingWorld(run, threads);
  } catch (const std::exception& e) {
    refusal = e.what();
    return std::nullopt;
  }
  using Clock = std::chrono::steady_clock;
  world->step();  // the first step builds the neighbour list: not the pace of the others
  const auto start = Clock::now();
  const auto secondsSince = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  std::size_t steps = 0;
  while (steps < 1000 && world->time() < run.duration && secondsSince() < budgetSeconds) {
    world->step();
    ++steps;
  }
  const double elapsed = secondsSince();
  if (steps == 0) return 0.0;
  const double stepsLeft = std::max(0.0, (run.duration - from) / run.settings.timeStep);
  return elapsed / static_cast<double>(steps) * stepsLeft;
}

SlowRunWatch::SlowRunWatch(const RunSpec& run, double startedAt, int threads)
    : run_(run), threads_(threads), started_(std::chrono::steady_clock::now()), startedAt_(startedAt),
      nextProbe_(run.engine == EngineKind::Event ? firstPaceProbe : -1) {}

std::optional<std::string> SlowRunWatch::afterStep(double t) {
  if (nextProbe_ < 0) return std::nullopt;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
  if (wall < nextProbe_) return std::nullopt;
  nextProbe_ = nextProbe_ < lastPaceProbe ? lastPaceProbe : -1;
  const RunPace pace{wall, startedAt_, t, run_.duration};
  if (!(projectedSeconds(pace) > slowRunLimitSeconds)) return std::nullopt;
  nextProbe_ = -1;
  std::string refusal;
  const auto packing = packingEstimate(run_, t, packingProbeSeconds, threads_, refusal);
  return slowRunWarning(run_.name, pace, slowRunLimitSeconds, packing, refusal);
}

}  // namespace fracviz
