#include "results/FrameSchedule.hpp"

#include <cmath>

namespace fracviz {

namespace {
// Step times are sums of the time step: a multiple of everyTime is reached within round-off.
constexpr double timeSlack = 1e-9;
}  // namespace

FrameSchedule::FrameSchedule(int every, double everyTime, bool events)
    : every_(every < 1 ? 1 : every), everyTime_(everyTime > 0 ? everyTime : 0), events_(events) {}

bool FrameSchedule::isFrame(double time, CommitKind kind) {
  bool frame = false;
  switch (kind) {
    case CommitKind::Start:
      start_ = time;
      nextTime_ = time + everyTime_;
      frame = true;
      break;
    case CommitKind::Event:
      frame = events_;
      break;
    case CommitKind::Step:
      if (everyTime_ > 0) {
        frame = time >= nextTime_ - timeSlack * everyTime_;
        if (frame) nextTime_ = start_ + (std::floor((time - start_) / everyTime_ + timeSlack) + 1) * everyTime_;
      } else {
        frame = ++steps_ % every_ == 0;
      }
      break;
  }
  lastWasFrame_ = frame;
  return frame;
}

void FrameSchedule::save(StateWriter& out) const {
  out.putInt(steps_);
  out.putDouble(start_);
  out.putDouble(nextTime_);
  out.putBool(lastWasFrame_);
}

void FrameSchedule::restore(StateReader& in) {
  steps_ = in.getInt();
  start_ = in.getDouble();
  nextTime_ = in.getDouble();
  lastWasFrame_ = in.getBool();
}

}  // namespace fracviz
