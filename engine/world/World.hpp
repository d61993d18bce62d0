#pragma once
// The composition: spheres, walls, normal laws, contact search, the integrator and the life of
// every collision (Defs. 1-3 located inside the step, Defs. 4-6 classified at the end).
#include "engine/core/Body.hpp"
#include "engine/contact/CollisionLog.hpp"
#include "engine/core/ContactFrame.hpp"
#include "engine/core/ContactGeometry.hpp"
#include "engine/friction/Friction.hpp"
#include "engine/contact/Interactions.hpp"
#include "engine/world/Integrator.hpp"
#include "engine/world/TouchingPairs.hpp"
#include "engine/laws/NormalLaw.hpp"
#include "engine/simulation/Simulation.hpp"

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace fracviz {

class StateWriter;
class StateReader;

struct WorldSettings {
  double timeStep = 1e-6;         // the nominal step; events split it
  Vec3 gravity = Vec3::Zero();
  double locateTolerance = 1e-9;  // event times are bracketed to this fraction of timeStep
  double decayThreshold = 1e-6;   // eq26: R below this fraction of the collision's peak R
  double touchTolerance = 1e-9;   // overlaps at t = 0 up to this fraction of the pair's smaller radius count as touching
  // Events are located by re-stepping only the spheres near them (World::collisionsNear), with the
  // same bits as re-stepping all; false re-steps all, for the tests that show it.
  bool nearResteps = true;
};

// A collision in progress.
struct ActiveCollision {
  CollisionRecord record;  // filled in as the collision goes
  int i = 0;               // sphere index
  int j = 0;               // sphere index, or wall index if record.withWall
  std::unique_ptr<NormalLawState> law;
  const NormalLaw* lawType = nullptr;
  ContactFrame frame;
  // At the newest committed point:
  ContactGeometry geometry;
  double normalVelocity = 0;
  double rawForce = 0;    // the law's value
  double force = 0;       // applied: max(0, raw) unless the law allows tension
  double previousRawForce = 0;
  FrictionState friction = FrictionState::None;
  const FrictionParameters* frictionLaw = nullptr;
  Vec3 tangentialForce = Vec3::Zero();  // on i
  double requiredTangential = 0;        // rolling/static: the constraint force before the mu_s N bound
};

class World final : public Simulation {
 public:
  World(std::vector<Sphere> spheres, std::vector<Wall> walls, MotionState initial, Interactions laws,
        WorldSettings settings);

  // Advance to the next multiple of the time step, or to the first collision event before it.
  void step() override;
  // Step until time >= t.
  void advanceTo(double t);
  // Close the run: collisions still going are logged as unfinished, and the log is sorted by id (a
  // collision is numbered at its begin and logged at its end); with a sink, every record held back
  // is handed on.
  void finish() override;

  // Checkpoints (engine/core/StateArchive.hpp): everything that decides the steps to come: the state,
  // the rates and the integrator's history, every collision in progress with its law's history,
  // frame and friction state, the residual overlaps, the log (with a sink: the records held back)
  // and the counters. restore() needs a
  // World built from the same scene (same spheres, walls and laws); it then continues exactly as
  // the saved one would have, bit for bit. Throws StateArchiveError if the state does not fit
  // (the World is then half restored: discard it).
  void save(StateWriter& out) const override;
  void restore(StateReader& in) override;

  using Observer = std::function<void(const World&, CommitKind)>;
  void setObserver(Observer o) { observer_ = std::move(o); }
  void observeCommits(CommitObserver observer) override;

  double time() const override { return state_.t; }
  const MotionState& state() const override { return state_; }
  const MotionRates& rates() const { return rates_; }
  const std::vector<Sphere>& spheres() const override { return spheres_; }
  const std::vector<Wall>& walls() const override { return walls_; }
  const WorldSettings& settings() const { return settings_; }
  const std::vector<ActiveCollision>& active() const { return active_; }
  std::vector<ContactView> contacts() const override;  // active(), as the outputs read it
  std::vector<OverlapBeyondRadius> takeOverlapsBeyondRadius() override;
  const CollisionLog& log() const override { return log_; }
  void streamCollisions(CollisionSink* sink) override;
  std::size_t stepCount() const override { return steps_; }
  std::size_t eventCount() const override { return events_; }
  // The rate evaluations made so far by this World (the integrator's, and those of the re-steps that
  // locate the events, which may cover only the spheres near them), not kept in checkpoints.
  std::size_t evaluationCount() const { return evaluations_; }

  // Geometry and normal kinematics of any sphere pair at the current state (in contact or not).
  ContactGeometry pairGeometry(int i, int j) const override;
  double pairNormalVelocity(int i, int j) const override;

  // Per-sphere loads at the current state, read from the rates: the sum of the contact forces
  // m (a - g) and of the contact torques J alpha on sphere `sphere` (an index; zero when it is in
  // no collision).
  Vec3 contactForce(int sphere) const override;
  Vec3 contactTorque(int sphere) const override;

  double kineticEnergy() const;  // translational + rotational
  Vec3 momentum() const;
  Vec3 angularMomentum() const;  // about the origin

 private:
  struct Candidate;
  struct Key {
    int i, j;
    bool wall;
    auto operator<=>(const Key&) const = default;
  };

  // What to say when a trial state `s` is not finite: the time, the first particle concerned and
  // the collisions it is in (overlap, force), so the user can find the contact that blew up.
  std::string nonFiniteReport(const MotionState& s) const;
  ContactGeometry geometryOf(const MotionState& s, int i, int j, bool wall) const;
  double normalVelocityOf(const MotionState& s, const ContactGeometry& g, int i, int j, bool wall) const;
  NormalSample sampleOf(const MotionState& s, const ActiveCollision& c, ContactGeometry& g) const;

  // The rates of `s`. With `loads`, also what each collision contributed, in the order of active_.
  // With `only` (indices into active_, ascending), of those collisions alone: the rates of a sphere
  // all of whose collisions are among them are the same, bit for bit (locate's re-steps).
  struct ContactLoad {
    ContactGeometry geometry;
    double rate = 0;       // d overlap / dt
    double raw = 0;        // the normal law's value
    double normal = 0;     // the applied normal force
    Vec3 force = Vec3::Zero();  // tangential, on i
    double required = 0;   // rolling, static: the constraint force before the mu_s N bound
  };
  // With `spheres` (the spheres of `only`'s collisions, at least), only their columns of `out` are
  // set: the others are left as they were.
  void evaluate(const MotionState& s, const StepSpan& span, MotionRates& out,
                std::vector<ContactLoad>* loads = nullptr, const std::vector<std::size_t>* only = nullptr,
                const std::vector<Eigen::Index>* spheres = nullptr) const;
  // The collisions whose rates locate's re-steps need for `candidates` (see there), ascending, and
  // their spheres with the candidates' (the only ones the re-steps move, ascending); or none when
  // the whole system must be re-stepped.
  struct NearResteps {
    std::vector<std::size_t> collisions;
    std::vector<Eigen::Index> spheres;
  };
  std::optional<NearResteps> collisionsNear(const std::vector<Candidate>& candidates) const;
  // The spheres a candidate's event is about: (i, j), j -1 against a wall.
  std::pair<int, int> spheresOf(const Candidate& cand) const;
  bool updateFrictionStates();  // true if a state changed
  Vec3 slipOf(const MotionState& s, const ActiveCollision& c) const;
  RotationalStop rotationalStopOf(const ActiveCollision& c) const;
  void commit(const MotionState& s, const StepSpan& span);
  void refreshCommitted(const StepSpan& span);
  void notify(CommitKind kind);

  std::vector<Candidate> detect(const MotionState& from, const MotionState& to);
  void locate(const MotionState& from, double h, std::vector<Candidate>& candidates);
  void completeRegularStep(const MotionState& s, double from);
  void restartAfterEvents();
  std::size_t indexOf(int collisionId) const;
  void begin(const Candidate& c);
  int clusterSize(const Candidate& c) const;
  void end(std::size_t index, EndCriterion criterion);
  void logEnded(const CollisionRecord& rec);  // every record logged: to log_, or to the sink in order of id
  int lowestOpenId() const;                   // the lowest id in progress, else the next to be given
  Outcome classify(const ActiveCollision& c, EndCriterion criterion) const;
  void forgetSeparated();

  std::vector<Sphere> spheres_;
  std::vector<double> radius_;
  std::vector<Wall> walls_;
  Interactions laws_;
  WorldSettings settings_;
  MotionState state_;
  MotionRates rates_;
  Integrator integrator_;
  TouchingPairs touching_{0.0};  // its skin, a tenth of the smallest diameter, is set with the spheres
  std::vector<ActiveCollision> active_;
  std::map<Key, double> residual_;  // overlap left by a collision that ended with the pair overlapping
  std::vector<OverlapBeyondRadius> beyondRadius_;  // found since takeOverlapsBeyondRadius()
  CollisionLog log_;  // with a sink: the records held until every lower id has ended (IdOrderRelease)
  CollisionSink* sink_ = nullptr;
  Observer observer_;
  long long gridIndex_ = 0;
  double startTime_ = 0;
  int nextId_ = 1;
  std::size_t steps_ = 0, events_ = 0;
  mutable std::size_t evaluations_ = 0;
  int stalled_ = 0;  // consecutive event steps that did not advance the time
  MotionState trial_, located_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<ContactLoad> loads_;             // of the newest committed point
  MotionRates scratchRates_;                   // rate evaluations that only look at the loads
  std::vector<ContactLoad> scratchLoads_;
};

}  // namespace fracviz
