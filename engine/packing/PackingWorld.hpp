#pragma once
// A fixed-step engine for dense packings, beside the event-located World.
//
// World locates every collision event by re-stepping the whole system (Defs. 1-3 to 1e-9 of a
// step), which is exact but costs O(N) per event: a settling packing has an event every few
// microseconds. PackingWorld takes the standard DEM step instead, velocity Verlet with one force
// evaluation per step (as LAMMPS' nve/sphere), and locates each contact's begin and end inside the
// step from that pair's own motion: between the two half kicks every sphere drifts on a straight
// line, so the pair's crossing time is the root of a quadratic (engine/events/DriftCrossing.hpp). The
// collision log gets those times; the normal law's history (the fractional memory) starts at the
// located t_b. The forces themselves are sampled at the step points, as in LAMMPS.
//
// The hot loop: a Verlet neighbour list with a skin (engine/packing/NeighbourList.hpp), one contact slot
// per list entry (its state and law history, carried across rebuilds), no allocation per step for
// the linear law and for the fractional law with the fast memory, whose collisions keep their
// memory in the engine's own records (engine/laws/fractional/FixedStepMemory.hpp); the collision log grows unless
// PackingSettings::collisionLog is off, and the other laws allocate their state when a collision
// begins. OpenMP over the spheres: each pair's force is computed once, by the thread that owns its
// first sphere, and each sphere sums its own pairs, then the pairs listed against it, then its
// walls, in the list's order: the result is the same bit for bit for any thread count. (With
// friction the threads take chunks of spheres, and the rolling contacts are held in one serial
// pass: docs/numerics.md, "The packing engine".)
//
// Scope: spheres and plane walls, gravity, every normal law (the linear law inline, the fractional
// law's fast memory in the engine's records, the others through NormalLawState), eq24-eq26 ends and
// the re-contact rule as in World, and World's friction (torsion-sliding, rolling and static with
// the same switches, checked at the steps; the rolling contacts held one after the other in a fixed
// order). Clusters count as binary (a conversion degree that depends on the cluster size sees 2). A
// run reaches it through the scene's "engine": {"type": "packing"} (scene/WorldBuilder.hpp).
#include "engine/packing/BalancedBlocks.hpp"
#include "engine/core/Body.hpp"
#include "engine/contact/Interactions.hpp"
#include "engine/contact/CollisionLog.hpp"
#include "engine/packing/NeighbourList.hpp"
#include "engine/laws/NormalLaw.hpp"
#include "engine/simulation/Simulation.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace fracviz {

struct StepContact;       // one neighbour entry's collision state, what every step touches (engine/contact/FixedStepContact.hpp)
struct StepHistory;       // the rest of it: what only its begin and end touch, and the law's own state
struct FixedStepLaw;      // a normal law, with the linear law's coefficients inline
struct PackingEnded;      // a collision that ended in the current step, before it is logged
struct StepFriction;      // a neighbour entry's friction state (when its friction is on: engine/contact/FixedStepFriction.hpp)
struct PackingConstraints; // a chunk's held (rolling and static) contacts, for their tangential force (eq37)
class FixedStepMemory;
struct MemoryLine;        // storage of the fixed-step fractional memories (engine/contact/FixedStepContact.hpp)

struct PackingSettings {
  double timeStep = 1e-6;
  Vec3 gravity = Vec3::Zero();
  double skin = 0;               // neighbour-list skin in m; 0: a tenth of the smallest diameter
  int threads = 0;               // 0: OpenMP's default (OMP_NUM_THREADS)
  double decayThreshold = 1e-6;  // eq26, as WorldSettings
  double touchTolerance = 1e-9;  // as WorldSettings
  // false: collisions that end are counted (endedCount) but not recorded. A settling packing ends
  // about 10 collisions per sphere per 1000 steps (rattling), so a log held in memory (no sink
  // attached) grows by ~1 KB per sphere per 1000 steps.
  bool collisionLog = true;
};

class PackingWorld final : public Simulation {
 public:
  // Throws std::invalid_argument for a configuration it cannot run (missing laws, bad settings,
  // overlaps at t = 0 beyond the touch tolerance), with what and where.
  PackingWorld(std::vector<Sphere> spheres, std::vector<Wall> walls, MotionState initial, Interactions laws,
               PackingSettings settings);
  ~PackingWorld();
  PackingWorld(PackingWorld&&) noexcept;

  void step() override;       // one time step
  void advanceTo(double t);   // steps until time >= t (within 1e-9 of a step)
  void finish() override;     // contacts still going are logged as unfinished (numbered as they are: in order)

  double time() const override { return state_.t; }
  const MotionState& state() const override { return state_; }
  const std::vector<Sphere>& spheres() const override { return spheres_; }
  const std::vector<Wall>& walls() const override { return walls_; }
  const PackingSettings& settings() const { return settings_; }
  // Ended collisions in the order they ended (within a step: by sphere, then partner, walls last);
  // ids number the log in that order.
  const CollisionLog& log() const override { return log_; }
  void streamCollisions(CollisionSink* sink) override { sink_ = sink; }  // ids are given at the end: already in order
  std::size_t endedCount() const { return ended_; }  // collisions ended so far, logged or not
  std::size_t stepCount() const override { return steps_; }
  std::size_t eventCount() const override { return 0; }  // no step is split: events are located per contact
  // By sphere, then partner (walls after the spheres). A collision gets its id when it ends, so
  // record.id is 0 here. The frame is the carried one with friction, else eq02's at the current normal.
  std::vector<ContactView> contacts() const override;
  std::vector<OverlapBeyondRadius> takeOverlapsBeyondRadius() override;
  ContactGeometry pairGeometry(int i, int j) const override;
  double pairNormalVelocity(int i, int j) const override;
  std::size_t contactCount() const;      // sphere-sphere collisions in progress
  std::size_t wallContactCount() const;  // sphere-wall collisions in progress
  const NeighbourList& neighbours() const { return neighbours_; }
  // The fast fractional memory on the engine's step that the sphere-sphere (wall: sphere-wall)
  // collisions keep in the engine's own records, or null: another law, or one whose memory does
  // not fit the step (FixedStepMemory::fits), keeps its NormalLawState.
  const FixedStepMemory* fixedStepMemory(bool wall = false) const;
  int threads() const { return threads_; }
  // The threads' blocks of spheres in the frictionless sweep and the drift (their shares: the
  // bench; a test feeds them busy times to skew them, which must change no result).
  const BalancedBlocks& blocks() const { return blocks_; }
  BalancedBlocks& blocks() { return blocks_; }

  Vec3 contactForce(int sphere) const override;  // m (a - g) at the current state
  Vec3 contactTorque(int sphere) const override;  // J alpha at the current state
  void observeCommits(CommitObserver observer) override { observer_ = std::move(observer); }  // each step

  // Checkpoints (engine/core/StateArchive.hpp): the state and accelerations, the positions the neighbour
  // list was built at (restore() builds the same list from them), every contact slot that holds a
  // state with its law's history, the log and the counters. restore() needs a PackingWorld built
  // from the same scene (any thread count); it then continues bit for bit as the saved one would
  // have. Throws StateArchiveError if the state does not fit (discard the half-restored world).
  void save(StateWriter& out) const override;
  void restore(StateReader& in) override;
  double kineticEnergy() const;         // translational + rotational
  Vec3 momentum() const;

 private:
  // The forces at the state (t, x, and v at the half step), with the contacts' begins and ends;
  // kick: then the second half kick of velocity Verlet. False if a velocity is then not finite.
  bool computeAccelerations(bool kick);
  // Rolling and static contacts (eq37, eq371) of chunk c's spheres (each pair with its first
  // sphere), all from the accelerations with every held force of the last step (holdRolling):
  // their forces, written to the per-entry loads, and their friction states for the next step.
  void holdRollingContacts(std::size_t chunk);
  void rebuildNeighbours();     // the list, with every contact slot carried to its new entry
  void sizeForces();            // the per-entry loads (and held flags), zero, for the list's entries
  template <class Visit>
  void forEachCollision(Visit&& visit) const;
  CollisionRecord recordSoFar(std::size_t i, std::size_t entry, int partner, bool wall) const;
  void saveSlots(StateWriter& out, bool wall) const;
  void restoreSlots(StateReader& in, bool wall);
  void collectEnded();
  void stick(PackingEnded& e);
  void logRecord(CollisionRecord& r);  // every record logged: numbered, then to log_ or the sink

  std::vector<Sphere> spheres_;
  std::vector<double> radius_, inverseMass_;
  std::vector<Wall> walls_;
  Interactions laws_;
  PackingSettings settings_;
  int threads_ = 1;
  // Each thread's spheres in the drift and the frictionless sweep, sized to its measured speed.
  BalancedBlocks blocks_;
  MotionState state_;
  Eigen::Matrix3Xd acceleration_, angularAcceleration_;
  Eigen::Matrix3Xd pairForce_;  // per neighbour entry: the force on its first sphere
  // With friction: per neighbour entry, the torques on its first and second sphere, and the state.
  bool sphereFriction_ = false, wallFriction_ = false;
  Eigen::Matrix3Xd pairTorqueI_, pairTorqueJ_;
  // With wall friction: per sphere-wall entry, the force and torque on the sphere (while active).
  Eigen::Matrix3Xd wallForce_, wallTorque_;
  // With friction: per sphere-sphere entry, whether it is a held (rolling or static) contact at
  // this step; per sphere, how many it has (walls included).
  std::vector<std::uint8_t> pairHeld_;
  std::vector<std::uint16_t> heldContacts_;
  std::vector<StepFriction> pairFrictions_, wallFrictions_;
  std::vector<PackingConstraints> constraintsByChunk_;  // per chunk of spheres (friction's dynamic schedule)
  NeighbourList neighbours_;
  std::vector<StepContact> pairContacts_, wallContacts_;  // per neighbour entry
  std::vector<StepHistory> pairHistories_, wallHistories_;
  std::vector<MemoryLine> pairMemory_, wallMemory_;  // per neighbour entry, FixedStepLaw::memoryLines each
  std::vector<std::uint8_t> pairStatus_, wallStatus_;         // ContactStatus, per neighbour entry
  std::unique_ptr<FixedStepLaw> sphereLaw_, wallLaw_;
  std::vector<std::vector<PackingEnded>> endedByThread_;
  std::vector<std::vector<OverlapBeyondRadius>> beyondRadiusByThread_;  // this step's, by thread
  std::vector<OverlapBeyondRadius> beyondRadius_;  // found since takeOverlapsBeyondRadius()
  CollisionLog log_;
  CollisionSink* sink_ = nullptr;
  std::size_t logged_ = 0;  // records logged, to log_ or the sink: the last id given
  CommitObserver observer_;
  double startTime_ = 0;
  std::size_t steps_ = 0;
  std::size_t ended_ = 0;
};

}  // namespace fracviz
