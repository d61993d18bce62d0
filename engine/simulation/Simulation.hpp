#pragma once
// What a run drives and its outputs read, whichever engine computes it: World (the paper's steps,
// every collision event located system-wide, Defs. 1-3) or PackingWorld (fixed steps for dense
// packings, each event located per contact). The scene's "engine" chooses (docs/scenes.md).
#include "engine/core/Body.hpp"
#include "engine/contact/CollisionLog.hpp"
#include "engine/contact/CollisionSink.hpp"
#include "engine/core/ContactFrame.hpp"
#include "engine/core/ContactGeometry.hpp"
#include "engine/friction/Friction.hpp"

#include <cstddef>
#include <functional>
#include <vector>

namespace fracviz {

class StateWriter;
class StateReader;

// What an observer is told about a committed state. The engine itself reports Step and Event;
// Start is for observers that record the initial state before the first step.
enum class CommitKind { Start, Step, Event };

// A collision in progress at the current state, as the outputs show it.
struct ContactView {
  int i = 0;                 // sphere index
  int j = 0;                 // sphere index, or wall index if record.withWall
  CollisionRecord record;    // so far: the bodies' ids, t_b, the peaks; id 0 where the engine numbers at the end
  ContactGeometry geometry;
  double normalVelocity = 0;  // d overlap / dt
  double force = 0;           // the applied normal force R
  Vec3 tangentialForce = Vec3::Zero();  // on i
  FrictionState friction = FrictionState::None;
  ContactFrame frame;         // the local frame (eq02), carried along the contact (PackingWorld without friction: eq02 now)
};

// A collision whose overlap passed the smaller radius of its two bodies (CollisionRecord::beyondRadius),
// when it first did.
struct OverlapBeyondRadius {
  int first = 0, second = 0;  // sphere ids; second: the wall's id if withWall
  bool withWall = false;
  double time = 0;
  double overlap = 0;
  double radius = 0;          // the smaller radius it passed
  int smaller = 0;            // the id of the sphere with that radius
};

class Simulation {
 public:
  virtual ~Simulation() = default;

  virtual void step() = 0;    // one step (World: or to the next collision event inside it)
  // Close the run: collisions still going are logged as unfinished, and the log is then in order of
  // id, as the outputs list it. With a sink attached they go to the sink, and every record has then
  // been handed on.
  virtual void finish() = 0;

  virtual double time() const = 0;
  virtual const MotionState& state() const = 0;
  virtual const std::vector<Sphere>& spheres() const = 0;
  virtual const std::vector<Wall>& walls() const = 0;
  // The records kept in memory: every one logged so far without a sink; with a sink, only those
  // World holds back until a lower id ends (none after finish()).
  virtual const CollisionLog& log() const = 0;
  // Hands every record logged from now on to `sink` (not owned; it must outlive the run or be
  // detached with nullptr) instead of keeping it in log(). Attach before the first step, or right
  // after restore() with the sink continued from the same checkpoint.
  virtual void streamCollisions(CollisionSink* sink) = 0;
  virtual std::size_t stepCount() const = 0;
  virtual std::size_t eventCount() const = 0;  // steps split at a collision event (0 for PackingWorld)

  virtual std::vector<ContactView> contacts() const = 0;  // the collisions in progress
  // The collisions whose overlap passed a radius since the last call, in a fixed order; each is
  // reported once, at the first step it did (not again after a restore).
  virtual std::vector<OverlapBeyondRadius> takeOverlapsBeyondRadius() = 0;
  // Geometry and normal kinematics of any sphere pair at the current state (in contact or not).
  virtual ContactGeometry pairGeometry(int i, int j) const = 0;
  virtual double pairNormalVelocity(int i, int j) const = 0;
  // The sum of the contact forces m (a - g) and torques J alpha on a sphere (an index).
  virtual Vec3 contactForce(int sphere) const = 0;
  virtual Vec3 contactTorque(int sphere) const = 0;

  // Called at every committed state, after the engine's own bookkeeping; nullptr: none.
  using CommitObserver = std::function<void(const Simulation&, CommitKind)>;
  virtual void observeCommits(CommitObserver observer) = 0;

  // Checkpoints (engine/core/StateArchive.hpp): restore() continues bit for bit from what save() wrote,
  // in an engine built from the same scene.
  virtual void save(StateWriter& out) const = 0;
  virtual void restore(StateReader& in) = 0;
};

}  // namespace fracviz
