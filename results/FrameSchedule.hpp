#pragma once
// Which committed states of a run are output frames (docs/scenes.md, `output`): the start, then
// every `every`-th step or the first step at or after every multiple of `everyTime` seconds, and,
// if `events`, every commit at a collision event (begin or end; also the Walton-Braun
// loading/unloading switch, where the engine stops the step too). Every output that writes frames
// (timeseries.csv, the VTK frames, run.h5) follows the same schedule, so frame k is the same state in all.
#include "engine/core/StateArchive.hpp"
#include "engine/simulation/Simulation.hpp"

namespace fracviz {

class FrameSchedule {
 public:
  // every >= 1 steps; everyTime > 0 seconds replaces `every` (0: not used).
  FrameSchedule(int every, double everyTime, bool events);

  // Called once per commit, in order (Start first): is this state a frame?
  bool isFrame(double time, CommitKind kind);

  // After the last commit of a run: true when that commit was not a frame, so the final state
  // should be written as one more frame.
  bool finalStateMissing() const { return !lastWasFrame_; }

  // Checkpoints: where the schedule stands.
  void save(StateWriter& out) const;
  void restore(StateReader& in);

 private:
  int every_;
  double everyTime_;
  bool events_;
  long long steps_ = 0;
  double start_ = 0;
  double nextTime_ = 0;
  bool lastWasFrame_ = false;
};

}  // namespace fracviz
