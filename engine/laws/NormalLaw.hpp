#pragma once
// One interface for the normal (repulsive) force laws. A law holds its parameters; each collision
// gets its own NormalLawState holding that collision's history.
#include <cstddef>
#include <memory>
#include <optional>
#include <string>

namespace fracviz {

class StateWriter;
class StateReader;
class FixedStepMemory;

// The normal kinematics of a collision at time t. `overlap` is measured from the collision's
// reference (zero, or the residual overlap of an earlier collision of the pair: docs/physics.md).
struct NormalSample {
  double t = 0;
  double overlap = 0;  // zeta >= 0 while in collision
  double rate = 0;     // d zeta / dt (> 0 approaching)
};

// The integrator step the evaluation belongs to, [from, to]. Laws with a singular term use it to
// integrate that term over the step instead of sampling it (fractional law, 1 < a < 2).
struct StepSpan {
  double from = 0;
  double to = 0;
};

class NormalLawState {
 public:
  virtual ~NormalLawState() = default;
  // Raw normal force R at a trial point after the last committed one (may be negative: the caller
  // clips to max(0, R) unless the law allows tension). Does not change the state.
  virtual double force(const NormalSample& s, const StepSpan& span) const = 0;
  // Accept s as the newest point of this collision's history.
  virtual void commit(const NormalSample& s) = 0;
  // Positive while the law stays on its current branch; where it reaches zero the force's slope
  // jumps (hysteretic loading -> unloading). The world locates that point like a collision event
  // so no integrator step straddles the kink. Laws without branches never change sign.
  virtual double branchIndicator(const NormalSample& /*s*/) const { return 1.0; }
  // Checkpoints (engine/core/StateArchive.hpp): save() writes what commit() has accumulated; restore()
  // reads it back into a state that the same law began in the same context. A state that keeps
  // nothing writes nothing, but says so by overriding both.
  virtual void save(StateWriter& out) const = 0;
  virtual void restore(StateReader& in) = 0;

  // The bytes from this object's start that force() and commit() read, 0 if not known: the packing
  // engine prefetches them a few spheres ahead, as the states are scattered over the heap.
  std::size_t hotBytes() const { return hotBytes_; }

 protected:
  std::size_t hotBytes_ = 0;
};

// What the world knows about a collision when it begins.
struct CollisionContext {
  // Bodies (spheres and walls) in the connected cluster of collisions going on at t_b, this one
  // included: 2 for a binary collision.
  int clusterSize = 2;
  // The overlap the collision starts from: the residual of the pair's last collision (re-contact
  // rule, docs/physics.md), 0 for a first contact. The samples' overlaps are measured from it; a law
  // with a plastic state reads that state's history from it (Walton-Braun).
  double referenceOverlap = 0;
};

// A law whose force is R = k zeta + c zeta' with no history: an engine may evaluate it inline.
struct LinearForm {
  double stiffness = 0;
  double damping = 0;
};

// A law whose collisions, stepped at one fixed step, keep their memory in records the engine lays
// out (engine/laws/fractional/FixedStepMemory.hpp): R = coefficient * memory.advance(...).
struct FixedStepForm {
  std::shared_ptr<const FixedStepMemory> memory;
  double coefficient = 0;
};

class NormalLaw {
 public:
  virtual ~NormalLaw() = default;
  // A new collision starting at `atBegin` (overlap ~ 0).
  std::unique_ptr<NormalLawState> begin(const NormalSample& atBegin, const CollisionContext& context = {}) const {
    return start(atBegin, context);
  }
  // True if R may turn negative (attractive) before the overlap closes: Cundall-Strack "linear1".
  virtual bool allowsTension() const { return false; }
  virtual std::string name() const = 0;
  // The forms a fixed-step engine can evaluate without a NormalLawState per collision; none by
  // default. fixedStepForm: for a binary collision (clusters count as binary there) at step `step`.
  virtual std::optional<LinearForm> linearForm() const { return std::nullopt; }
  virtual std::optional<FixedStepForm> fixedStepForm(double /*step*/) const { return std::nullopt; }

 protected:
  virtual std::unique_ptr<NormalLawState> start(const NormalSample& atBegin, const CollisionContext& context) const = 0;
};

}  // namespace fracviz
