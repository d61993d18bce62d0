#pragma once
// pair_style fractional: fracviz's contact model as a LAMMPS pair style for atom_style sphere
// (docs/lammps.md). Each contact is stepped by the packing engine's own code
// (engine/contact/FixedStepContact.hpp): its begin and end located inside the step from the pair's
// drift, the normal law from the registry (engine/laws/LawRegistry.hpp) by name, eq24-eq26 ends,
// the re-contact rule and Def. 3's stick; the sphere-wall contacts are fix fracviz/walls's
// (lammps/FixWalls.hpp), on the same code. With `friction`, the paper's torsion-sliding, rolling
// and static friction, stepped as the packing engine steps it (engine/contact/FixedStepFriction.hpp):
// the held contacts' forces are solved once every other force is known, in fix fracviz/history's
// post_force, which comes after every other fix's.
//
//   pair_style fractional [horizon T] [decay X] [touch X] [beyond warn|error] [log FILE]
//   pair_coeff I J LAW name value ... [friction name value ...]
//       (the law's registered parameters, and the friction's as a scene names them, by name)
//
// It needs `newton off` (a pair across two ranks is computed on both, each for its own atom:
// lammps/ContactSlots.hpp), `comm_modify vel yes`, `atom_modify map array|hash` and, in a periodic
// direction, a box at least twice the neighbour reach.
#include "engine/contact/CollisionRecord.hpp"
#include "engine/contact/FixedStepContact.hpp"
#include "engine/core/ContactGeometry.hpp"
#include "engine/friction/Friction.hpp"
#include "engine/core/Body.hpp"
#include "engine/laws/LawRegistry.hpp"
#include "lammps/ContactSlots.hpp"

#include <pair.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace fracviz {
class AtomicFile;
}

namespace fracviz::lammps {

class FixContactHistory;
class FixWalls;

class PairFractional : public LAMMPS_NS::Pair {
 public:
  static constexpr const char* style = "fractional";

  explicit PairFractional(LAMMPS_NS::LAMMPS* instance);
  ~PairFractional() override;
  void compute(int eflag, int vflag) override;
  void settings(int narg, char** arg) override;
  void coeff(int narg, char** arg) override;
  void init_style() override;
  double init_one(int i, int j) override;

  // A law given as LAW name value ... [friction name value ...] (`command` names it in messages);
  // returns its index for ContactSlot::law. fix fracviz/walls adds its law here too, so the history
  // fix restores both.
  int addLaw(const std::string& command, int narg, char** arg);
  // The history fix's view: the law of a slot (ContactSlot::law), built at the first run.
  const FixedStepLaw& law(int index) const { return *laws_.at(static_cast<std::size_t>(index)).kernel; }
  const FrictionParameters& friction(int index) const { return laws_.at(static_cast<std::size_t>(index)).friction; }
  bool anyFriction() const;

  // Friction's held (rolling and static) contacts of this step, found by compute() and fix
  // fracviz/walls (`second` -1 for a wall), and each atom's count of them, local and ghost.
  struct HeldContact {
    SlotFriction* block = nullptr;  // its slot's friction
    int first = 0, second = -1;     // local or ghost indices
    ContactGeometry g;
    double normalForce = 0;
    const FrictionParameters* friction = nullptr;
    bool again = false;  // a step already taken (a run's setup): its change of then, again
    Vec3 change = Vec3::Zero();  // holdContacts': the block's heldChange, beside the list it is applied from
  };
  // A frictional contact's friction at this step (slot.friction()), after its normal force R: loads
  // on the atoms this rank owns (a, and b or the wall: b -1), the held ones listed for
  // holdContacts. again: the step was already taken (a run's setup). A pair gives the separation
  // d = x_b - x_a and |d| it has computed (so its geometry needs no second square root); a wall
  // gives wall, and d null.
  void stepFriction(ContactSlot& slot, const FrictionParameters& p, int a, int b, const Wall* wall, const Vec3* d,
                    double distance, double R, bool again);
  int heldContacts(int i) const { return heldCount_[static_cast<std::size_t>(i)]; }
  // fix fracviz/history's forward communication: a ghost's total force, torque and held contacts.
  void setGhostResponse(int i, const Vec3& total, const Vec3& turning, int held);
  // Every held contact's tangential force (holdRolling) from the atoms' forces and torques so far,
  // the change applied to this rank's atoms, and the contacts' states for the next step. After
  // every other force, and the ghosts' (setGhostResponse).
  void holdContacts();
  // The simulated time at `step`. LAMMPS's own clock restarts at 0 after read_restart (this
  // version does not save it), so the history fix saves this one and sets it back (setClock).
  double timeAt(LAMMPS_NS::bigint step) const;
  void setClock(LAMMPS_NS::bigint step, double time) {
    clockStep_ = step;
    clockTime_ = time;
    clockSet_ = true;
  }
  // What fix fracviz/walls steps its contacts with: the settings, the history, the log.
  double decayThreshold() const { return decay_; }
  FixContactHistory& history() { return *history_; }
  void setWalls(FixWalls* walls) { walls_ = walls; }
  // A collision that ended at this step, logged by this rank (kept only with `log FILE`).
  bool logging() const { return !logFile_.empty(); }
  void logEnded(const CollisionRecord& record);
  // A new slot's pair touching at the first force evaluation (t = 0): the collision starts past
  // that overlap, up to the touch tolerance; a deeper one stops the run, naming `command` and the
  // pair (`what`).
  void admitAtStart(ContactSlot& slot, double overlap, double smaller, double t, const std::string& command,
                    const std::function<std::string()>& what);
  // A collision's overlap passed a radius: a warning, or with `beyond error` the run's end.
  void overlapBeyondRadius(const std::string& message);
  // An impulse on a (and its opposite on b) at end_of_step; -1: not on this rank, or a wall.
  void addStick(int a, int b, const Vec3& impulse) { sticks_.push_back(Stick{a, b, impulse}); }
  // end_of_step: the stick impulses of this step's Def. 3 ends on this rank's atoms.
  void applySticks();
  // end_of_step: the collisions ended so far to the log file (log FILE), every few steps, so that
  // they do not pile up in memory. post_run: those and the ones still going (unfinished), the file
  // complete. Both collective.
  void flushLogAtStep();
  void writeCollisionLog();

 private:
  struct PairLaw {
    const LawSpec* spec = nullptr;
    LawValues values;
    std::string text;  // as given, for messages
    std::shared_ptr<const NormalLaw> law;
    std::unique_ptr<FixedStepLaw> kernel;
    FrictionParameters friction;  // frictionless unless `friction` is given
  };
  struct Ended {
    LAMMPS_NS::bigint step = 0;
    CollisionRecord record;
  };
  struct Stick {
    int a = -1, b = -1;  // local indices of the first and second atom, -1 where not on this rank
    Vec3 impulse = Vec3::Zero();  // on a
  };

  int lawIndex(int itype, int jtype) const;
  FrictionParameters frictionFrom(const std::string& where, int narg, char** arg);
  void applyTangential(int a, int b, const Vec3& onA, const Vec3& torqueA, const Vec3& torqueB);
  void applyNormal(double R, const Vec3& normal, int a, int b, const Vec3& d);
  void indexSlots();
  void buildLaws();
  std::vector<CollisionRecord> unfinished();  // this rank's collisions in progress, as unfinished records
  std::vector<CollisionRecord> gathered(const std::vector<Ended>& mine);
  void flushLog();
  AtomicFile& logOut();
  std::size_t appendRows(std::vector<CollisionRecord>& rows, std::size_t id);

  double horizon_ = 0;  // the fractional memory's horizon, s; 0: the first run's length
  double decay_ = 1e-6;
  double touch_ = 1e-9;
  bool beyondFails_ = false;
  std::string logFile_;
  bool logWritten_ = false;
  std::unique_ptr<AtomicFile> logOut_;  // rank 0, during a run: the log's temporary file
  std::uintmax_t loggedBytes_ = 0;      // its length after its last ended row
  std::size_t loggedRows_ = 0;          // ended rows written (the last id given)
  std::vector<PairLaw> laws_;
  std::vector<int> lawOfTypes_;  // (ntypes + 1)^2, an index into laws_, -1 unset
  double builtStep_ = 0;         // the step the laws' fixed-step forms are for
  double maxRadius_ = 0;
  bool admitted_ = false;
  bool clockSet_ = false;
  LAMMPS_NS::bigint clockStep_ = 0;
  double clockTime_ = 0;  // the touching pairs of t = 0 are admitted at the first force evaluation
  FixContactHistory* history_ = nullptr;
  FixWalls* walls_ = nullptr;
  std::vector<Ended> ended_;
  std::vector<Stick> sticks_;
  std::vector<int> slotOfEntry_;  // per neighbour list entry, in the list's order (indexSlots)
  std::vector<std::uint8_t> statusOfEntry_;  // its slot's status (ContactStatus), Apart without one
  std::vector<int> holderOfEntry_;           // the local atom that holds its slot
  std::vector<HeldContact> held_;
  std::vector<int> heldCount_;               // per local and ghost atom
  std::vector<Vec3> ghostForce_, ghostTorque_;  // per atom; a ghost's, from its owner
};

}  // namespace fracviz::lammps
