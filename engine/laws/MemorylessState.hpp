#pragma once
// The state of a collision under a law whose force depends on the overlap and its rate alone
// (linear, Kuwabara-Kono, Hertz): nothing to commit, nothing to checkpoint.
#include "engine/laws/NormalLaw.hpp"

#include <memory>
#include <utility>

namespace fracviz {

// force(sample) -> R; a small value type (the law's coefficients).
template <class Force>
class MemorylessState final : public NormalLawState {
 public:
  explicit MemorylessState(Force force) : force_(std::move(force)) {}
  double force(const NormalSample& s, const StepSpan&) const override { return force_(s); }
  void commit(const NormalSample&) override {}
  void save(StateWriter&) const override {}  // no history
  void restore(StateReader&) override {}

 private:
  Force force_;
};

template <class Force>
std::unique_ptr<NormalLawState> memorylessState(Force force) {
  return std::make_unique<MemorylessState<Force>>(std::move(force));
}

}  // namespace fracviz
