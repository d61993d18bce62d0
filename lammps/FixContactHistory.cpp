#include "lammps/FixContactHistory.hpp"

#include "engine/core/StateArchive.hpp"
#include "lammps/LammpsMessages.hpp"
#include "lammps/PairFractional.hpp"

#include <atom.h>
#include <comm.h>
#include <force.h>
#include <modify.h>
#include <neighbor.h>
#include <update.h>

#include <algorithm>
#include <cstring>

namespace fracviz::lammps {

using LAMMPS_NS::tagint;

FixContactHistory::FixContactHistory(LAMMPS_NS::LAMMPS* instance, int narg, char** arg) : Fix(instance, narg, arg) {
  if (narg != 3) failAll(error, std::string("fix ") + style + " takes no arguments");
  restart_peratom = 1;
  restart_global = 1;
  create_attribute = 1;
  maxexchange_dynamic = 1;
  comm_forward = 7;  // a ghost's force, torque and held contacts (post_force)
  grow_arrays(atom->nmax);
  atom->add_callback(LAMMPS_NS::Atom::GROW);
  atom->add_callback(LAMMPS_NS::Atom::RESTART);
}

FixContactHistory::~FixContactHistory() {
  atom->delete_callback(id, LAMMPS_NS::Atom::GROW);
  atom->delete_callback(id, LAMMPS_NS::Atom::RESTART);
}

int FixContactHistory::setmask() {
  using namespace LAMMPS_NS::FixConst;
  return PRE_EXCHANGE | POST_NEIGHBOR | POST_FORCE | END_OF_STEP | POST_RUN;
}

void FixContactHistory::init() {
  if (!force->pair || !dynamic_cast<PairFractional*>(force->pair))
    failAll(error, std::string("fix ") + style + " belongs to pair_style fractional, which is not defined");
  if (!pair().anyFriction()) return;
  // The held contacts' forces need every other force: no fix may add one after them.
  bool after = false;
  for (int k = 0; k < modify->nfix; ++k) {
    if (modify->fix[k] == this) {
      after = true;
      continue;
    }
    if (after && (modify->fmask[k] & LAMMPS_NS::FixConst::POST_FORCE))
      failAll(error, std::string("fix ") + modify->fix[k]->id + " (" + modify->fix[k]->style +
                         ") adds its forces after pair_style fractional's friction solves its held contacts, which "
                         "need every force: define it before the first run");
  }
}

void FixContactHistory::setup(int vflag) { post_force(vflag); }

void FixContactHistory::post_force(int) {
  if (!pair().anyFriction()) return;
  comm->forward_comm_fix(this);
  pair().holdContacts();
}

int FixContactHistory::pack_forward_comm(int n, int* list, double* buf, int, int*) {
  double** f = atom->f;
  double** torque = atom->torque;
  int m = 0;
  for (int k = 0; k < n; ++k) {
    const int j = list[k];
    for (int c = 0; c < 3; ++c) buf[m++] = f[j][c];
    for (int c = 0; c < 3; ++c) buf[m++] = torque[j][c];
    buf[m++] = pair().heldContacts(j);
  }
  return m;
}

void FixContactHistory::unpack_forward_comm(int n, int first, double* buf) {
  int m = 0;
  for (int i = first; i < first + n; ++i, m += 7)
    pair().setGhostResponse(i, Vec3(buf[m], buf[m + 1], buf[m + 2]), Vec3(buf[m + 3], buf[m + 4], buf[m + 5]),
                            static_cast<int>(buf[m + 6]));
}

PairFractional& FixContactHistory::pair() const { return *static_cast<PairFractional*>(force->pair); }

// Local atoms i and j meet directly, as a pair of one rank's list, not through a periodic image of
// one of them (then each holds its own copy, as a pair across two ranks does). The box is at least
// twice the list's reach in a periodic direction (PairFractional::init_style), so never both.
bool FixContactHistory::direct(int i, int j) const {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) d2 += (atom->x[i][k] - atom->x[j][k]) * (atom->x[i][k] - atom->x[j][k]);
  return d2 < neighbor->cutneighmaxsq;
}

namespace {

void putSlot(StateWriter& out, const ContactSlot& s, const FixedStepLaw& law) {
  out.putInt(s.partner);
  out.putInt(s.law);
  out.putDouble(s.overlap);
  out.putDouble(s.rate);
  out.putInt(s.steppedAt);
  out.putDouble(s.appliedForce);
  saveStepContact(out, s.status, s.contact, s.history, law, s.record());
  const SlotFriction* friction = s.friction();
  out.putBool(friction != nullptr);
  if (!friction) return;
  putStepFriction(out, friction->state);
  out.putVector(friction->tangentialForce);
  out.putVector(friction->torqueFirst);
  out.putVector(friction->torqueSecond);
  out.putBool(friction->held);
  out.putVector(friction->heldChange);
}

std::vector<double> asDoubles(const StateWriter& out) {
  const std::vector<unsigned char>& bytes = out.bytes();
  std::vector<double> buf(2 + (bytes.size() + sizeof(double) - 1) / sizeof(double));
  buf[0] = static_cast<double>(buf.size());
  buf[1] = static_cast<double>(bytes.size());
  std::memcpy(buf.data() + 2, bytes.data(), bytes.size());
  return buf;
}

}  // namespace

// Through the archive: a law's state (NormalLawState) has no copy of its own.
ContactSlot FixContactHistory::copyOf(const ContactSlot& s) const {
  StateWriter out;
  out.putSize(1);
  putSlot(out, s, pair().law(s.law));
  return std::move(unpacked(asDoubles(out).data()).front());
}

std::vector<double> FixContactHistory::packed(const AtomContacts& slots, const AtomContacts* extra) const {
  // A slot that is apart (its pair separated since the last list) holds nothing to keep.
  auto kept = [](const AtomContacts* part) {
    return part ? static_cast<std::size_t>(std::count_if(part->begin(), part->end(),
                                                         [](const ContactSlot& s) { return s.status != Apart; }))
                : 0;
  };
  StateWriter out;
  out.putSize(kept(&slots) + kept(extra));
  for (const AtomContacts* part : {&slots, extra})
    if (part)
      for (const ContactSlot& s : *part)
        if (s.status != Apart) putSlot(out, s, pair().law(s.law));
  return asDoubles(out);
}

AtomContacts FixContactHistory::unpacked(const double* buf) const {
  const auto bytes = static_cast<std::size_t>(buf[1]);
  StateReader in(reinterpret_cast<const unsigned char*>(buf + 2), bytes);
  AtomContacts slots;
  try {
    for (std::size_t k = in.getSize(); k-- > 0;) {
      ContactSlot s;
      s.partner = static_cast<tagint>(in.getInt());
      s.law = static_cast<int>(in.getInt());
      s.overlap = in.getDouble();
      s.rate = in.getDouble();
      s.steppedAt = in.getInt();
      s.appliedForce = in.getDouble();
      const FixedStepLaw& law = pair().law(s.law);
      // The slot's friction follows its law as the input gives it now: switched on across a
      // restart, a collision in progress starts its friction at the next step, as at a begin;
      // switched off, the saved friction state is read and dropped.
      s.blocks = ContactBlocks(law.memoryLines, pair().friction(s.law).enabled());
      restoreStepContact(in, s.status, s.contact, s.history, law, s.record());
      if (in.getBool()) {
        SlotFriction saved;
        saved.state = getStepFriction(in);
        saved.tangentialForce = in.getVector();
        saved.torqueFirst = in.getVector();
        saved.torqueSecond = in.getVector();
        saved.held = in.getBool();
        saved.heldChange = in.getVector();
        if (SlotFriction* friction = s.friction()) *friction = saved;
      }
      slots.push_back(std::move(s));
    }
    in.expectEnd();
  } catch (const std::exception& e) {
    failOne(error, std::string("fix ") + style + ": a contact's saved state does not fit: " + e.what());
  }
  return slots;
}

void FixContactHistory::grow_arrays(int nmax) { contacts_.resize(static_cast<std::size_t>(nmax)); }

// Atom::sort and the exchange move an atom's data from i to j; i is not read again before it is
// written, so the slots are moved, not copied.
void FixContactHistory::copy_arrays(int i, int j, int) {
  if (i != j) contacts_[static_cast<std::size_t>(j)] = std::move(contacts_[static_cast<std::size_t>(i)]);
}

void FixContactHistory::set_arrays(int i) { contacts_[static_cast<std::size_t>(i)].clear(); }

void FixContactHistory::setup_pre_exchange() { pre_exchange(); }

// Every same-rank pair's slot copied to its higher-tag atom too, so that each atom has its own copy
// if the exchange parts them; and the room the largest atom's slots need in the exchange buffer.
void FixContactHistory::pre_exchange() {
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; ++i)
    for (std::size_t k = 0; k < of(i).size(); ++k) {
      const ContactSlot& s = of(i)[k];
      if (s.status == Apart || isWall(s) || s.partner < atom->tag[i]) continue;
      const int j = atom->map(s.partner);
      if (j < 0 || j >= nlocal || !direct(i, j) || findSlot(of(j), atom->tag[i])) continue;
      ContactSlot copy = copyOf(s);
      copy.partner = atom->tag[i];
      of(j).push_back(std::move(copy));
    }
  int largest = 0;
  for (int i = 0; i < nlocal; ++i)
    if (!of(i).empty()) largest = std::max(largest, static_cast<int>(packed(of(i)).size()));
  maxexchange = largest;
}

void FixContactHistory::setup_post_neighbor() { post_neighbor(); }

// After the exchange: slots of pairs that are apart are dropped, and a pair now on one rank keeps
// only the lower-tag atom's copy (moved there if only the higher-tag atom brought one).
void FixContactHistory::post_neighbor() {
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; ++i) {
    AtomContacts& slots = of(i);
    for (std::size_t k = 0; k < slots.size();) {
      ContactSlot& s = slots[k];
      bool drop = s.status == Apart;
      if (!drop && !isWall(s) && s.partner < atom->tag[i]) {
        const int j = atom->map(s.partner);
        if (j >= 0 && j < nlocal && direct(i, j)) {
          if (!findSlot(of(j), atom->tag[i])) {
            ContactSlot moved = std::move(s);
            moved.partner = atom->tag[i];
            of(j).push_back(std::move(moved));
          }
          drop = true;
        }
      }
      if (drop) {
        slots.erase(slots.begin() + static_cast<std::ptrdiff_t>(k));
      } else {
        ++k;
      }
    }
  }
}

void FixContactHistory::write_restart(FILE* fp) {
  if (comm->me != 0) return;
  const double clock[2] = {static_cast<double>(update->ntimestep), pair().timeAt(update->ntimestep)};
  const int size = sizeof clock;
  std::fwrite(&size, sizeof size, 1, fp);
  std::fwrite(clock, sizeof clock, 1, fp);
}

void FixContactHistory::restart(char* buf) {
  double clock[2];
  std::memcpy(clock, buf, sizeof clock);
  pair().setClock(static_cast<LAMMPS_NS::bigint>(clock[0]), clock[1]);
}

void FixContactHistory::end_of_step() {
  pair().applySticks();
  pair().flushLogAtStep();
}

void FixContactHistory::post_run() { pair().writeCollisionLog(); }

int FixContactHistory::pack_exchange(int i, double* buf) {
  const std::vector<double> values = packed(of(i));
  std::copy(values.begin(), values.end(), buf);
  return static_cast<int>(values.size());
}

int FixContactHistory::unpack_exchange(int nlocal, double* buf) {
  of(nlocal) = unpacked(buf);
  return static_cast<int>(buf[0]);
}

// Called for every local atom, in order, by write_restart: at the first, the slots that lower-tag
// partners on this rank hold for each atom are gathered, so that each atom's record has them.
void FixContactHistory::gatherHeldFor() {
  const int nlocal = atom->nlocal;
  restartExtra_.clear();
  restartExtra_.resize(static_cast<std::size_t>(nlocal));
  for (int i = 0; i < nlocal; ++i)
    for (const ContactSlot& s : of(i)) {
      if (s.status == Apart || isWall(s) || s.partner < atom->tag[i]) continue;
      const int j = atom->map(s.partner);
      if (j < 0 || j >= nlocal || !direct(i, j)) continue;
      ContactSlot copy = copyOf(s);
      copy.partner = atom->tag[i];
      restartExtra_[static_cast<std::size_t>(j)].push_back(std::move(copy));
    }
}

int FixContactHistory::pack_restart(int i, double* buf) {
  if (i == 0) gatherHeldFor();
  const std::vector<double> values = packed(of(i), &restartExtra_.at(static_cast<std::size_t>(i)));
  std::copy(values.begin(), values.end(), buf);
  return static_cast<int>(values.size());
}

// The restart's values of this fix for atom nlocal: the nth block of its extra values.
void FixContactHistory::unpack_restart(int nlocal, int nth) {
  double* extra = atom->extra[nlocal];
  int m = 0;
  for (int k = 0; k < nth; ++k) m += static_cast<int>(extra[m]);
  AtomContacts slots = unpacked(extra + m);
  // An atom's record may hold a pair twice (its own copy and its partner's): one is kept.
  AtomContacts unique;
  for (ContactSlot& s : slots)
    if (s.status != Apart && !findSlot(unique, s.partner)) unique.push_back(std::move(s));
  of(nlocal) = std::move(unique);
}

int FixContactHistory::size_restart(int i) {
  if (i == 0) gatherHeldFor();
  return static_cast<int>(packed(of(i), &restartExtra_.at(static_cast<std::size_t>(i))).size());
}

int FixContactHistory::maxsize_restart() {
  int largest = 2;
  gatherHeldFor();
  for (int i = 0; i < atom->nlocal; ++i)
    largest = std::max(largest, static_cast<int>(packed(of(i), &restartExtra_[static_cast<std::size_t>(i)]).size()));
  return largest;
}

double FixContactHistory::memory_usage() {
  double bytes = static_cast<double>(contacts_.capacity() * sizeof(AtomContacts));
  for (const AtomContacts& slots : contacts_)
    for (const ContactSlot& s : slots)
      bytes += static_cast<double>(sizeof(ContactSlot) + s.blocks.lines() * sizeof(MemoryLine));
  return bytes;
}

}  // namespace fracviz::lammps
