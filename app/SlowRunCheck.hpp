#pragma once
// A warning for a run that the event engine will take long over (docs/scenes.md, "The packing
// engine"): its cost per particle-step grows with the number of spheres, since every collision
// begin and end splits the step for the whole system. After the first seconds of a variant on the
// event engine its pace is projected to the end; past a minute, it says so, with what the packing
// engine, timed on the same scene for a moment, would take.
#include "scene/Scene.hpp"

#include <chrono>
#include <optional>
#include <string>

namespace fracviz {

// How long a variant has run and how far it got in that time.
struct RunPace {
  double wallSeconds = 0;  // since its first step
  double simulatedFrom = 0, simulatedTo = 0;  // s: where it started (a restart: the checkpoint), where it is
  double duration = 0;     // s: where it ends
};

// The wall time left at this pace, s (infinite when no simulated time has passed yet).
double projectedSeconds(const RunPace& pace);

// The warning for `variantName` when the projection passes `limitSeconds`, else nothing.
// `packingSeconds` is the packing engine's estimate for the same remaining time, or nothing, with
// `packingRefusal` saying why the packing engine cannot run the scene.
std::optional<std::string> slowRunWarning(const std::string& variantName, const RunPace& pace, double limitSeconds,
                                          std::optional<double> packingSeconds, const std::string& packingRefusal);

// The packing engine's wall time for the rest of `run` from simulated time `from`, from a few of
// its steps timed here (at most about `budgetSeconds`). Nothing, with `refusal` set, when the
// packing engine cannot run the scene (its message).
std::optional<double> packingEstimate(const RunSpec& run, double from, double budgetSeconds, int threads,
                                      std::string& refusal);

// A variant watched as it runs: on the event engine its pace is judged after 2 s and once more
// after 20 s (the spheres may not have met yet at the first look), and the first projection past a
// minute gives the warning, once. On the packing engine it never warns.
class SlowRunWatch {
 public:
  // `startedAt`: the simulated time of the variant's first step (a restart: the checkpoint's).
  SlowRunWatch(const RunSpec& run, double startedAt, int threads);
  // After each step, at simulated time `t`: the warning when it is due, else nothing.
  std::optional<std::string> afterStep(double t);

 private:
  const RunSpec& run_;
  int threads_;
  std::chrono::steady_clock::time_point started_;
  double startedAt_;
  double nextProbe_;  // wall seconds since started_; negative: no more
};

// "2.0 s", "7.1 min", "3.2 h": a duration for a message.
std::string durationText(double seconds);

}  // namespace fracviz
