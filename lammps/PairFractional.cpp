#include "lammps/PairFractional.hpp"

#include "engine/contact/CollisionOutcome.hpp"
#include "engine/contact/ContactLifecycle.hpp"
#include "engine/contact/FixedStepFriction.hpp"
#include "engine/core/ContactGeometry.hpp"
#include "engine/core/NumberText.hpp"
#include "engine/core/Prefetch.hpp"
#include "lammps/FixContactHistory.hpp"
#include "lammps/FixWalls.hpp"
#include "lammps/InputNumber.hpp"
#include "lammps/LammpsMessages.hpp"
#include "results/AtomicFile.hpp"
#include "results/CollisionLogWriter.hpp"
#include "scene/FrictionReader.hpp"

#include <atom.h>
#include <comm.h>
#include <domain.h>
#include <force.h>
#include <memory.h>
#include <modify.h>
#include <neigh_list.h>
#include <neighbor.h>
#include <update.h>

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <tuple>

namespace fracviz::lammps {

using LAMMPS_NS::bigint;
using LAMMPS_NS::tagint;

namespace {

// How many neighbour entries ahead compute() fetches the slots.
constexpr std::size_t slotAhead = 8;

// The collision log leaves memory every this many steps: about 150 bytes per collision are held
// until then.
constexpr bigint logFlushEvery = 100;

// A law parameter's interval, as a message says it.
std::string intervalText(const LawParameter& p) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (p.high == inf) return std::string(p.lowClosed ? ">= " : "> ") + formatNumber(p.low);
  if (p.low == -inf) return std::string(p.highClosed ? "<= " : "< ") + formatNumber(p.high);
  return std::string("in ") + (p.lowClosed ? "[" : "(") + formatNumber(p.low) + ", " + formatNumber(p.high) +
         (p.highClosed ? "]" : ")");
}

bool inInterval(const LawParameter& p, double v) {
  return (p.lowClosed ? v >= p.low : v > p.low) && (p.highClosed ? v <= p.high : v < p.high);
}

// A parameter's value as the registry keeps it: a number, a flag as 0/1, a choice as its index.
double lawValue(LAMMPS_NS::Error* error, const std::string& where, const LawParameter& p, const char* text) {
  const std::string what = where + " " + p.name;
  switch (p.kind) {
    case LawParameter::Kind::Number: {
      const double v = inputNumber(error, what, text);
      if (!inInterval(p, v)) failAll(error, what + " must be " + intervalText(p) + " (" + text + " given)");
      return v;
    }
    case LawParameter::Kind::Flag: {
      const std::string s = text;
      if (s == "yes" || s == "true" || s == "1") return 1;
      if (s == "no" || s == "false" || s == "0") return 0;
      failAll(error, what + " must be yes or no (\"" + s + "\" given)");
    }
    case LawParameter::Kind::Choice: break;
  }
  std::string choices;
  for (std::size_t k = 0; k < p.choices.size(); ++k) {
    if (p.choices[k] == text) return static_cast<double>(k);
    choices += (k ? ", " : "") + p.choices[k];
  }
  failAll(error, what + " must be one of " + choices + " (\"" + text + "\" given)");
}

Vec3 vec(const double* p) { return Vec3(p[0], p[1], p[2]); }

// LAMMPS's solid sphere (fix nve/sphere's), as fracviz's Sphere::solid.
double inertiaOf(double mass, double radius) { return 0.4 * mass * radius * radius; }

// The records as doubles, for the gather to rank 0 (every field collisions.csv writes).
constexpr int recordValues = 19;
void putRecord(std::vector<double>& out, bigint step, const CollisionRecord& r) {
  const double v[recordValues] = {static_cast<double>(step), static_cast<double>(r.withWall), static_cast<double>(r.first),
                                  static_cast<double>(r.second), r.beginTime, r.endTime,
                                  static_cast<double>(r.end), static_cast<double>(r.outcome),
                                  static_cast<double>(r.deformed), r.referenceOverlap, static_cast<double>(r.clusterSize),
                                  r.peakForce, r.minForce, r.peakOverlap, static_cast<double>(r.beyondRadius),
                                  r.residualOverlap, r.normalVelocityBegin, r.normalVelocityEnd, 0.0};
  out.insert(out.end(), v, v + recordValues);
}
std::pair<bigint, CollisionRecord> getRecord(const double* v) {
  CollisionRecord r;
  r.withWall = v[1] != 0;
  r.first = static_cast<int>(v[2]);
  r.second = static_cast<int>(v[3]);
  r.beginTime = v[4];
  r.endTime = v[5];
  r.end = static_cast<EndCriterion>(static_cast<int>(v[6]));
  r.outcome = static_cast<Outcome>(static_cast<int>(v[7]));
  r.deformed = v[8] != 0;
  r.referenceOverlap = v[9];
  r.clusterSize = static_cast<int>(v[10]);
  r.peakForce = v[11];
  r.minForce = v[12];
  r.peakOverlap = v[13];
  r.beyondRadius = v[14] != 0;
  r.residualOverlap = v[15];
  r.normalVelocityBegin = v[16];
  r.normalVelocityEnd = v[17];
  return {static_cast<bigint>(v[0]), r};
}

}  // namespace

PairFractional::PairFractional(LAMMPS_NS::LAMMPS* instance) : Pair(instance) {
  single_enable = 0;
  restartinfo = 0;  // after read_restart the input script gives pair_style and pair_coeff again
  no_virial_fdotr_compute = 1;
  finitecutflag = 1;
}

PairFractional::~PairFractional() {
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
  if (modify && modify->find_fix(FixContactHistory::id) >= 0) modify->delete_fix(FixContactHistory::id);
}

void PairFractional::settings(int narg, char** arg) {
  for (int k = 0; k < narg; k += 2) {
    const std::string key = arg[k];
    if (k + 1 >= narg) failAll(error, "pair_style fractional " + key + " needs a value");
    const char* value = arg[k + 1];
    if (key == "horizon") {
      horizon_ = inputNumber(error, "pair_style fractional horizon", value);
      if (!(horizon_ > 0)) failAll(error, "pair_style fractional horizon must be > 0 (" + std::string(value) + " given)");
    } else if (key == "decay") {
      decay_ = inputNumber(error, "pair_style fractional decay", value);
      if (!(decay_ > 0 && decay_ < 1))
        failAll(error, "pair_style fractional decay must be in (0, 1) (" + std::string(value) + " given)");
    } else if (key == "touch") {
      touch_ = inputNumber(error, "pair_style fractional touch", value);
      if (!(touch_ >= 0 && touch_ <= 1e-3))
        failAll(error, "pair_style fractional touch must be in [0, 1e-3] (" + std::string(value) + " given)");
    } else if (key == "beyond") {
      const std::string given = value;
      if (given != "warn" && given != "error")
        failAll(error, "pair_style fractional beyond must be warn or error (" + given + " given)");
      beyondFails_ = given == "error";
    } else if (key == "log") {
      logFile_ = value;
      // A user's file is never replaced: the log goes to a new file, which later runs then rewrite.
      std::error_code ec;
      if (!logWritten_ && std::filesystem::symlink_status(logFile_, ec).type() != std::filesystem::file_type::not_found)
        failAll(error, "pair_style fractional log " + logFile_ +
                           ": the file exists, and fracviz-lammps writes its collision log only to a new file "
                           "(remove it, or name another)");
    } else {
      failAll(error, "pair_style fractional: unknown keyword " + key + " (it takes horizon, decay, touch, beyond, log)");
    }
  }
}

void PairFractional::coeff(int narg, char** arg) {
  if (narg < 3) failAll(error, "pair_coeff I J LAW name value ...: a law is needed (" + lawTypeList() + ")");
  if (!allocated) {
    allocated = 1;
    const int n = atom->ntypes;
    memory->create(setflag, n + 1, n + 1, "pair:setflag");
    memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) setflag[i][j] = 0;
    lawOfTypes_.assign(static_cast<std::size_t>((n + 1) * (n + 1)), -1);
  }
  int ilo = 0, ihi = 0, jlo = 0, jhi = 0;
  LAMMPS_NS::utils::bounds(__FILE__, __LINE__, arg[0], 1, atom->ntypes, ilo, ihi, error);
  LAMMPS_NS::utils::bounds(__FILE__, __LINE__, arg[1], 1, atom->ntypes, jlo, jhi, error);
  const int index = addLaw("pair_coeff", narg - 2, arg + 2);
  const int n = atom->ntypes;
  for (int i = ilo; i <= ihi; ++i)
    for (int j = std::max(jlo, i); j <= jhi; ++j) {
      setflag[i][j] = 1;
      lawOfTypes_[static_cast<std::size_t>(i * (n + 1) + j)] = index;
      lawOfTypes_[static_cast<std::size_t>(j * (n + 1) + i)] = index;
    }
}

int PairFractional::addLaw(const std::string& command, int narg, char** arg) {
  if (narg < 1) failAll(error, command + ": a law is needed (" + lawTypeList() + ")");
  if (!laws_.empty() && laws_.front().kernel)
    failAll(error, command + ": the laws are fixed once a run has begun (the contacts' histories use them)");
  PairLaw law;
  law.spec = findLaw(arg[0]);
  if (!law.spec) failAll(error, command + ": unknown law \"" + std::string(arg[0]) + "\" (one of " + lawTypeList() + ")");
  law.text = arg[0];
  const std::string where = command + " " + arg[0];
  int lawArgs = narg;  // the law's own arguments, before `friction`
  for (int k = 1; k < narg; k += 2)
    if (std::string(arg[k]) == "friction") {
      lawArgs = k;
      break;
    }
  for (int k = 1; k < lawArgs; k += 2) {
    const std::string name = arg[k];
    const auto p = std::find_if(law.spec->parameters.begin(), law.spec->parameters.end(),
                                [&](const LawParameter& q) { return q.name == name; });
    if (p == law.spec->parameters.end()) {
      std::string names;
      for (const LawParameter& q : law.spec->parameters) names += (names.empty() ? "" : ", ") + q.name;
      failAll(error, where + ": unknown parameter " + name + " (it takes " + names + ")");
    }
    if (k + 1 >= lawArgs) failAll(error, where + " " + name + " needs a value");
    law.values.set(name, lawValue(error, where, *p, arg[k + 1]));
    law.text += " " + name + " " + arg[k + 1];
  }
  for (const LawParameter& p : law.spec->parameters) {
    if (law.values.given(p.name)) continue;
    if (p.required) failAll(error, where + " needs " + p.name + " (" + p.meaning + ")");
    if (p.fallback) law.values.set(p.name, *p.fallback);
  }
  if (law.spec->rules)
    if (const auto broken = law.spec->rules(law.values)) failAll(error, where + " " + broken->parameter + " " + broken->expected);
  if (lawArgs < narg) {
    law.friction = frictionFrom(where, narg - lawArgs - 1, arg + lawArgs + 1);
    for (int k = lawArgs; k < narg; ++k) law.text += std::string(" ") + arg[k];
  }
  laws_.push_back(std::move(law));
  return static_cast<int>(laws_.size()) - 1;
}

// `friction name value ...`: the names and values of a scene's friction object (docs/scenes.md),
// checked as the scene loader checks them.
FrictionParameters PairFractional::frictionFrom(const std::string& where, int narg, char** arg) {
  nlohmann::json given = nlohmann::json::object();
  for (int k = 0; k < narg; k += 2) {
    if (k + 1 >= narg) failAll(error, where + " friction " + arg[k] + " needs a value");
    const std::string text = arg[k + 1];
    char* end = nullptr;
    const double number = std::strtod(text.c_str(), &end);
    if (!text.empty() && end == text.c_str() + text.size())
      given[arg[k]] = number;
    else
      given[arg[k]] = text;
  }
  try {
    return parseFriction(JsonReader(given, where + " friction"));
  } catch (const SceneError& e) {
    failAll(error, e.what());
  }
}

bool PairFractional::anyFriction() const {
  return std::any_of(laws_.begin(), laws_.end(), [](const PairLaw& l) { return l.friction.enabled(); });
}

int PairFractional::lawIndex(int itype, int jtype) const {
  return lawOfTypes_[static_cast<std::size_t>(itype * (atom->ntypes + 1) + jtype)];
}

// The laws at the run's step: the fixed-step memory is laid out for one step, so the step may not
// change once they are built.
void PairFractional::buildLaws() {
  if (!laws_.empty() && laws_.front().kernel) {
    if (update->dt != builtStep_)
      failAll(error, "pair_style fractional: the time step changed from " + formatNumber(builtStep_) + " to " +
                         formatNumber(update->dt) + " s; its fractional memories are laid out for one step");
    return;
  }
  const double horizon =
      horizon_ > 0 ? horizon_ : static_cast<double>(update->endstep - update->beginstep) * update->dt;
  if (!(horizon > 0)) failAll(error, "pair_style fractional: give horizon T (s), the age the law's memory covers");
  for (PairLaw& l : laws_) {
    try {
      l.law = l.spec->make(l.values, LawContext{horizon});
    } catch (const std::exception& e) {
      failAll(error, "the law " + l.text + ": " + e.what());
    }
    l.kernel = std::make_unique<FixedStepLaw>(*l.law, update->dt);
  }
  builtStep_ = update->dt;
}

void PairFractional::init_style() {
  if (!atom->sphere_flag) failAll(error, "pair_style fractional needs atom_style sphere");
  if (force->newton_pair)
    failAll(error, "pair_style fractional needs `newton off`: a pair across two ranks is computed on both");
  if (!comm->ghost_velocity) failAll(error, "pair_style fractional needs `comm_modify vel yes`");
  if (atom->map_style == 0) failAll(error, "pair_style fractional needs `atom_modify map array` (or hash)");
  if (laws_.empty()) failAll(error, "pair_style fractional: no pair_coeff given");
  const int n = atom->ntypes;
  for (int i = 1; i <= n; ++i)
    for (int j = i; j <= n; ++j)
      if (lawIndex(i, j) < 0)
        failAll(error, "pair_coeff for types " + std::to_string(i) + " " + std::to_string(j) + " is missing");
  buildLaws();
  neighbor->request(this, instance_me);

  if (modify->find_fix(FixContactHistory::id) < 0)
    modify->add_fix(std::string(FixContactHistory::id) + " all " + FixContactHistory::style);
  history_ = static_cast<FixContactHistory*>(modify->fix[modify->find_fix(FixContactHistory::id)]);

  double local = 0;
  for (int i = 0; i < atom->nlocal; ++i) local = std::max(local, atom->radius[i]);
  MPI_Allreduce(&local, &maxRadius_, 1, MPI_DOUBLE, MPI_MAX, world);
  // A contact is found by its partner's ID: in a periodic direction no pair may meet both directly
  // and through an image, nor through two images.
  const double reach = 2 * maxRadius_ + neighbor->skin;
  for (int k = 0; k < 3; ++k)
    if (domain->periodicity[k] && domain->prd[k] < 2 * reach)
      failAll(error, std::string("pair_style fractional: the periodic box is ") + formatNumber(domain->prd[k]) +
                         " m along " + "xyz"[k] + ", less than twice the neighbour reach (" + formatNumber(2 * reach) + " m)");
}

// Each neighbour entry's slot in its holder's list, or -1, and its status (kept beside the list, so
// that a pair apart is passed over without reading its slot): the list changes only when it is rebuilt,
// and a holder's slots are appended to between rebuilds, never removed (FixContactHistory's
// post_neighbor drops them, before the next rebuild's index).
void PairFractional::indexSlots() {
  const tagint* tag = atom->tag;
  const int nlocal = atom->nlocal;
  std::size_t entries = 0;
  for (int ii = 0; ii < list->inum; ++ii) entries += static_cast<std::size_t>(list->numneigh[list->ilist[ii]]);
  slotOfEntry_.assign(entries, -1);
  statusOfEntry_.assign(entries, Apart);
  holderOfEntry_.assign(entries, 0);
  std::size_t entry = 0;
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const int* jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; ++jj, ++entry) {
      const int j = jlist[jj] & NEIGHMASK;
      const int a = tag[i] < tag[j] ? i : j, b = a == i ? j : i;
      const int holder = j < nlocal ? a : i;
      holderOfEntry_[entry] = holder;
      AtomContacts& slots = history_->of(holder);
      if (slots.empty()) continue;
      const tagint partner = holder == a ? tag[b] : tag[a];
      for (std::size_t k = 0; k < slots.size(); ++k)
        if (slots[k].partner == partner) {
          slotOfEntry_[entry] = static_cast<int>(k);
          statusOfEntry_[entry] = slots[k].status;
        }
    }
  }
}

// Any two spheres that touch are within twice the largest radius.
double PairFractional::init_one(int, int) { return 2 * maxRadius_; }

void PairFractional::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  double** x = atom->x;
  double** v = atom->v;
  double** omega = atom->omega;
  const double* radius = atom->radius;
  const double* mass = atom->rmass;
  const tagint* tag = atom->tag;
  const int* type = atom->type;
  const int nlocal = atom->nlocal;
  const double h = update->dt;
  const double t = timeAt(update->ntimestep);
  const bool admitting = !admitted_;
  admitted_ = true;

  if (neighbor->ago == 0 || slotOfEntry_.empty()) indexSlots();
  const bool frictional = anyFriction();
  if (frictional) {
    const auto atoms = static_cast<std::size_t>(atom->nmax);
    heldCount_.assign(atoms, 0);
    ghostForce_.resize(atoms);
    ghostTorque_.resize(atoms);
    held_.clear();
  }
  const std::size_t entries = slotOfEntry_.size();
  std::size_t entry = 0;
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    const int* jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; ++jj, ++entry) {
      // The slots lie wherever the heap put each atom's list: the ones a few entries ahead are
      // fetched while this one is computed, every line of their hot bytes (a slot does not start
      // on a line).
      if (const std::size_t ahead = entry + slotAhead; ahead < entries && slotOfEntry_[ahead] >= 0) {
        prefetchBytes(history_->of(holderOfEntry_[ahead]).data() + slotOfEntry_[ahead], slotHotBytes);
      }
      // The slot's blocks (the record, the friction): half as far ahead, where that slot (which
      // says where they are) has arrived.
      if (const std::size_t ahead = entry + slotAhead / 2; ahead < entries && slotOfEntry_[ahead] >= 0) {
        const ContactBlocks& blocks =
            history_->of(holderOfEntry_[ahead])[static_cast<std::size_t>(slotOfEntry_[ahead])].blocks;
        if (blocks.lines() > 0) prefetchBytes(blocks.firstLine(), blocks.lines() * sizeof(MemoryLine));
      }
      const int j = jlist[jj] & NEIGHMASK;
      // The pair is oriented by tag, so that both ranks of a pair across two compute the same.
      const int a = tag[i] < tag[j] ? i : j, b = a == i ? j : i;
      const int holder = j < nlocal ? a : i;
      int& index = slotOfEntry_[entry];
      std::uint8_t& status = statusOfEntry_[entry];
      const Vec3 xa = vec(x[a]), d = vec(x[b]) - xa;
      const double ra = radius[a], rb = radius[b], reach = ra + rb, distance2 = d.squaredNorm();
      if (distance2 >= reach * reach && status != Active) {  // apart: the common case, the slot is not read
        if (status == Residual) history_->of(holder)[static_cast<std::size_t>(index)].status = status = Apart;
        continue;
      }
      AtomContacts& slots = history_->of(holder);
      ContactSlot* slot = index < 0 ? nullptr : &slots[static_cast<std::size_t>(index)];
      const double distance = std::sqrt(distance2), overlap = reach - distance, smaller = std::min(ra, rb);
      if (!slot) {
        holderOfEntry_[entry] = holder;
        index = static_cast<int>(slots.size());
        const int pairLaw = lawIndex(type[a], type[b]);
        slot = &addSlot(slots, holder == a ? tag[b] : tag[a], pairLaw, law(pairLaw), friction(pairLaw).enabled());
        if (admitting)
          admitAtStart(*slot, overlap, smaller, t, "pair_style fractional",
                       [&] { return "spheres " + std::to_string(tag[a]) + " and " + std::to_string(tag[b]); });
      }
      const Vec3 normal = d * (1 / distance);  // from a towards b
      const Vec3 va = vec(v[a]), u = vec(v[b]) - va;
      const double rate = -u.dot(normal);
      const bool again = slot->steppedAt == update->ntimestep;
      const double R = stepSlot(
          *slot, law(slot->law), update->ntimestep, overlap, rate, t, h, decay_, smaller,
          [&](double reference) { return pairCrossing(d, u, reach - reference, h); },
          [&](CollisionRecord& record) {
            record.first = static_cast<int>(tag[a]);
            record.second = static_cast<int>(tag[b]);
            if (stillClosing(record)) {
              sticks_.push_back(Stick{a < nlocal ? a : -1, b < nlocal ? b : -1,
                                      approachImpulse(normal, record.normalVelocityEnd, mass[a], mass[b])});
              record.normalVelocityEnd = 0;
            }
            if (a >= nlocal || !logging()) return;  // the rank of the lower tag logs it
            const ContactGeometry g = sphereSphere(xa, ra, vec(x[b]), rb);
            const Vec3 wa = vec(omega[a]), wb = vec(omega[b]);
            record.outcome = classifyOutcome(record.end, g, relativeVelocity(g, va, wa, vec(v[b]), wb), wa, wb, ra,
                                             record.normalVelocityBegin);
            ended_.push_back(Ended{update->ntimestep, record});
          },
          [&](double deepest) {
            if (a < nlocal)
              overlapBeyondRadius("spheres " + std::to_string(tag[a]) + " and " + std::to_string(tag[b]) + " overlap by " +
                                  formatNumber(deepest) + " m at t = " + formatNumber(t) +
                                  " s, past the radius of sphere " + std::to_string(ra <= rb ? tag[a] : tag[b]));
          });
      status = slot->status;
      applyNormal(R, normal, a, b, d);
      if (slot->friction()) stepFriction(*slot, friction(slot->law), a, b, nullptr, &d, distance, R, again);
    }
  }
}

void PairFractional::stepFriction(ContactSlot& slot, const FrictionParameters& p, int a, int b, const Wall* wall,
                                  const Vec3* d, double distance, double R, bool again) {
  SlotFriction& block = *slot.friction();
  StepFriction& f = block.state;
  double** x = atom->x;
  const double* radius = atom->radius;
  auto geometry = [&] {
    return wall ? sphereWall(vec(x[a]), radius[a], *wall) : sphereSphere(vec(x[a]), radius[a], radius[b], *d, distance);
  };
  if (again) {  // a run's setup at a step already taken: its loads of then, in the same order
    if (slot.status != Active || !(R > 0)) return;
    applyTangential(a, wall ? -1 : b, block.tangentialForce, block.torqueFirst, block.torqueSecond);
    if (block.held) held_.push_back(HeldContact{&block, a, wall ? -1 : b, geometry(), R, &p, true, block.heldChange});
    return;
  }
  block.tangentialForce = block.torqueFirst = block.torqueSecond = block.heldChange = Vec3::Zero();
  block.held = false;
  if (slot.status != Active) {
    f = StepFriction{};  // ended, or no collision: the next one starts afresh
    return;
  }
  if (!(R > 0)) {
    f.force = Vec3::Zero();
    return;
  }
  double** v = atom->v;
  double** omega = atom->omega;
  const double* mass = atom->rmass;
  const ContactGeometry g = geometry();
  const Vec3 vb = wall ? Vec3::Zero() : vec(v[b]), wb = wall ? Vec3::Zero() : vec(omega[b]);
  const RotationalStop stop =
      rotationalStop(inertiaOf(mass[a], radius[a]), wall ? 0.0 : inertiaOf(mass[b], radius[b]), update->dt);
  TangentialLoad load;
  if (!fracviz::stepFriction(f, p, g, vec(v[a]), vec(omega[a]), vb, wb, R, stop, load)) {
    block.held = true;
    held_.push_back(HeldContact{&block, a, wall ? -1 : b, g, R, &p, false});
    ++heldCount_[static_cast<std::size_t>(a)];
    if (!wall) ++heldCount_[static_cast<std::size_t>(b)];
  }
  block.tangentialForce = load.force;
  block.torqueFirst = load.torqueI;
  block.torqueSecond = wall ? Vec3::Zero() : load.torqueJ;
  applyTangential(a, wall ? -1 : b, load.force, load.torqueI, load.torqueJ);
}

// A tangential force on a (its opposite on b) and the torques, on the atoms this rank owns; b -1:
// a wall. The pair's virial as applyNormal's.
void PairFractional::applyTangential(int a, int b, const Vec3& onA, const Vec3& torqueA, const Vec3& torqueB) {
  double** f = atom->f;
  double** torque = atom->torque;
  const int nlocal = atom->nlocal;
  for (int k = 0; k < 3; ++k) {
    if (a < nlocal) {
      f[a][k] += onA[k];
      torque[a][k] += torqueA[k];
    }
    if (b >= 0 && b < nlocal) {
      f[b][k] -= onA[k];
      torque[b][k] += torqueB[k];
    }
  }
  if (evflag && b >= 0) {
    double** x = atom->x;
    ev_tally_xyz(a, b, nlocal, force->newton_pair, 0.0, 0.0, onA[0], onA[1], onA[2], x[a][0] - x[b][0],
                 x[a][1] - x[b][1], x[a][2] - x[b][2]);
  }
}

void PairFractional::setGhostResponse(int i, const Vec3& total, const Vec3& turning, int held) {
  const auto k = static_cast<std::size_t>(i);
  ghostForce_[k] = total;
  ghostTorque_[k] = turning;
  heldCount_[k] = held;
}

// All from the same forces (holdRolling), then applied: no held contact sees another's change.
void PairFractional::holdContacts() {
  double** f = atom->f;
  double** torque = atom->torque;
  double** omega = atom->omega;
  const double* radius = atom->radius;
  const double* mass = atom->rmass;
  const int nlocal = atom->nlocal;
  const double h = update->dt;
  auto response = [&](int i) {
    const auto k = static_cast<std::size_t>(i);
    const double inertia = inertiaOf(mass[i], radius[i]);
    const Vec3 total = i < nlocal ? vec(f[i]) : ghostForce_[k], turning = i < nlocal ? vec(torque[i]) : ghostTorque_[k];
    return BodyResponse{total / mass[i], turning / inertia, mass[i], inertia, heldCount_[k]};
  };
  for (std::size_t k = 0; k < held_.size(); ++k) {
    // The blocks lie wherever the heap put them: a few contacts ahead are fetched.
    if (k + 4 < held_.size()) prefetchBytes(held_[k + 4].block, sizeof(SlotFriction));
    HeldContact& c = held_[k];
    if (c.again) continue;  // its change of then (stepFriction) is the block's, in `change`
    const bool wall = c.second < 0;
    const BodyResponse bi = response(c.first);
    const BodyResponse bj = wall ? BodyResponse{} : response(c.second);
    const Vec3 relativeOmega = vec(omega[c.first]) - (wall ? Vec3::Zero() : vec(omega[c.second]));
    c.block->heldChange = c.change =
        settleHeld(c.block->state, *c.friction, c.g, bi, wall ? nullptr : &bj, relativeOmega, c.normalForce, h);
  }
  for (const HeldContact& c : held_)
    applyTangential(c.first, c.second, c.change, c.g.branchI.cross(c.change), c.g.branchJ.cross(-c.change));
  held_.clear();
}

// eq30: -R along the normal on the first atom, +R on the second, on those this rank owns; and the
// pair's virial (d: from the first atom to the second), so that LAMMPS's pressure includes the
// contacts. No energy is tallied: the laws with a memory or a hysteresis have none to give.
void PairFractional::applyNormal(double R, const Vec3& normal, int a, int b, const Vec3& d) {
  if (R == 0) return;
  double** f = atom->f;
  const Vec3 onFirst = -R * normal;
  for (int k = 0; k < 3; ++k) {
    if (a < atom->nlocal) f[a][k] += onFirst[k];
    if (b < atom->nlocal) f[b][k] -= onFirst[k];
  }
  if (evflag)
    ev_tally_xyz(a, b, atom->nlocal, force->newton_pair, 0.0, 0.0, onFirst[0], onFirst[1], onFirst[2], -d[0], -d[1], -d[2]);
}

double PairFractional::timeAt(bigint step) const {
  if (clockSet_) return clockTime_ + static_cast<double>(step - clockStep_) * update->dt;
  return update->atime + static_cast<double>(step - update->atimestep) * update->dt;
}

void PairFractional::applySticks() {
  double** v = atom->v;
  const double* mass = atom->rmass;
  for (const Stick& s : sticks_)
    for (int k = 0; k < 3; ++k) {
      if (s.a >= 0) v[s.a][k] += s.impulse[k] / mass[s.a];
      if (s.b >= 0) v[s.b][k] -= s.impulse[k] / mass[s.b];
    }
  sticks_.clear();
}

void PairFractional::admitAtStart(ContactSlot& slot, double overlap, double smaller, double t, const std::string& command,
                                  const std::function<std::string()>& what) {
  double start = 0;
  try {
    start = admitTouching(overlap, smaller, touch_, t, what);
  } catch (const std::invalid_argument& e) {
    failOne(error, command + ": " + e.what());
  }
  if (start > 0) {
    slot.contact.reference = start;
    slot.status = Residual;
  }
}

void PairFractional::overlapBeyondRadius(const std::string& message) {
  if (beyondFails_) failOne(error, message + " (pair_style fractional beyond error)");
  warn(error, message);
}

void PairFractional::logEnded(const CollisionRecord& record) {
  if (logging()) ended_.push_back(Ended{update->ntimestep, record});
}

std::vector<CollisionRecord> PairFractional::unfinished() {
  std::vector<CollisionRecord> out;
  for (int i = 0; i < atom->nlocal; ++i)
    for (const ContactSlot& s : history_->of(i)) {
      // A wall's (fix fracviz/walls lists them), or the lower tag's copy is logged.
      if (s.status != Active || isWall(s) || s.partner < atom->tag[i]) continue;
      const int j = atom->map(s.partner);
      const double smaller = j >= 0 ? std::min(atom->radius[i], atom->radius[j]) : atom->radius[i];
      CollisionRecord r = recordOf(s.contact, s.history, smaller);
      closeUnfinished(r, s.overlap, s.rate);
      r.first = static_cast<int>(atom->tag[i]);
      r.second = static_cast<int>(s.partner);
      out.push_back(r);
    }
  if (walls_) {
    const std::vector<CollisionRecord> onWalls = walls_->unfinished();
    out.insert(out.end(), onWalls.begin(), onWalls.end());
  }
  return out;
}

// Every rank's records to rank 0, in fracviz's order: by the step each ended in, then the first
// sphere, pairs before walls, then the partner. Collective; the other ranks get nothing back.
std::vector<CollisionRecord> PairFractional::gathered(const std::vector<Ended>& mine) {
  std::vector<double> sent;
  sent.reserve(mine.size() * recordValues);
  for (const Ended& e : mine) putRecord(sent, e.step, e.record);
  int count = static_cast<int>(sent.size());
  std::vector<int> counts(static_cast<std::size_t>(comm->nprocs)), offsets(counts.size());
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world);
  std::vector<double> all;
  if (comm->me == 0) {
    int total = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      offsets[r] = total;
      total += counts[r];
    }
    all.resize(static_cast<std::size_t>(total));
  }
  MPI_Gatherv(sent.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, 0, world);
  if (comm->me != 0) return {};
  std::vector<std::pair<bigint, CollisionRecord>> records;
  for (std::size_t k = 0; k + recordValues <= all.size(); k += recordValues) records.push_back(getRecord(all.data() + k));
  std::sort(records.begin(), records.end(), [](const auto& x, const auto& y) {
    return std::tuple(x.first, x.second.first, x.second.withWall, x.second.second) <
           std::tuple(y.first, y.second.first, y.second.withWall, y.second.second);
  });
  std::vector<CollisionRecord> out;
  out.reserve(records.size());
  for (auto& [step, r] : records) out.push_back(r);
  return out;
}

// The ended collisions so far go to the log's temporary file and leave memory: every
// logFlushEvery steps (all ranks at the same step) and at a run's end.
// Rank 0, during a run: the log's temporary file, opened at the run's first use: a new file, or
// the last run's cut back to its ended rows.
AtomicFile& PairFractional::logOut() {
  if (!logOut_) {
    logOut_ = loggedBytes_ > 0 ? std::make_unique<AtomicFile>(logFile_, loggedBytes_) : std::make_unique<AtomicFile>(logFile_);
    if (loggedBytes_ == 0) logOut_->stream() << collisionLogHeader;
  }
  return *logOut_;
}

// Rank 0: `rows` appended to the log, numbered from `id` + 1; the last id given.
std::size_t PairFractional::appendRows(std::vector<CollisionRecord>& rows, std::size_t id) {
  std::string line;
  for (CollisionRecord& r : rows) {
    r.id = static_cast<int>(++id);
    line.clear();
    appendCollisionRow(line, r);
    logOut().stream() << line;
  }
  return id;
}

void PairFractional::flushLog() {
  if (!logging()) return;
  std::vector<CollisionRecord> rows = gathered(ended_);
  ended_.clear();
  if (comm->me != 0) return;
  try {
    loggedRows_ = appendRows(rows, loggedRows_);
  } catch (const std::exception& e) {
    failOne(error, std::string("pair_style fractional log: ") + e.what());
  }
}

void PairFractional::flushLogAtStep() {
  if (logging() && update->ntimestep % logFlushEvery == 0) flushLog();
}

// The run's end: the ended rows, then the collisions still going as unfinished rows (their ids
// given again by the next run's ended rows), and the file complete under its name. A later run
// cuts the unfinished rows off and goes on from there.
void PairFractional::writeCollisionLog() {
  if (!logging()) return;
  flushLog();
  std::vector<Ended> going;
  for (const CollisionRecord& r : unfinished()) going.push_back(Ended{update->ntimestep, r});
  std::vector<CollisionRecord> rows = gathered(going);
  if (comm->me != 0) return;
  try {
    loggedBytes_ = logOut().flushedSize();
    appendRows(rows, loggedRows_);
    logOut_->commit();
    logOut_.reset();
    logWritten_ = true;
  } catch (const std::exception& e) {
    failOne(error, std::string("pair_style fractional log: ") + e.what());
  }
}

}  // namespace fracviz::lammps
