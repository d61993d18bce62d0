#pragma once
// The contacts an atom holds in the LAMMPS styles: one slot per partner that is in collision or
// left a residual overlap (the re-contact rule), with the contact model's own state
// (engine/contact/FixedStepContact.hpp), found by the partner's tag.
//
// Who holds a pair's slot: the styles run with `newton off`, so a pair whose atoms live on two
// ranks is computed on both, each rank for its own atom; each keeps its own copy, held by its own
// atom, and both copies evolve the same, bit for bit (same inputs, same order). A pair of two atoms
// on one rank is computed once, and its slot is held by the atom of the lower tag; one that meets
// through a periodic image is computed for each atom, as across two ranks.
#include "engine/contact/FixedStepContact.hpp"
#include "lammps/ContactBlocks.hpp"

#include <lmptype.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace fracviz::lammps {

// What every step of a collision reads comes first (slotHotBytes), with the place of its blocks,
// which the pair style fetches once the slot has arrived; what its begin and end read after.
struct ContactSlot {
  LAMMPS_NS::tagint partner = 0;  // an atom's tag; a wall: -(its index in fix fracviz/walls + 1)
  int law = 0;  // the pair style's law of this pair (PairFractional::lawIndex)
  std::uint8_t status = Apart;
  // The step it was last stepped at, and the normal force it applied then (stepSlot).
  LAMMPS_NS::bigint steppedAt = -1;
  double appliedForce = 0;
  ContactBlocks blocks;  // the fixed-step memory's record, and the friction with the law's friction on
  StepContact contact;
  // The overlap and its rate at the last step: an unfinished collision's end values in the log.
  double overlap = 0, rate = 0;
  StepHistory history;

  FixedStepMemory::Record* record() const { return blocks.record(); }
  SlotFriction* friction() const { return blocks.friction(); }
};

// The bytes of a slot that a step reads, from its start.
inline constexpr std::size_t slotHotBytes = offsetof(ContactSlot, history);

inline bool isWall(const ContactSlot& s) { return s.partner <= 0; }

// The slots of one atom, few (its contacts): a linear search is the fastest lookup.
using AtomContacts = std::vector<ContactSlot>;

inline ContactSlot* findSlot(AtomContacts& slots, LAMMPS_NS::tagint partner) {
  for (ContactSlot& s : slots)
    if (s.partner == partner) return &s;
  return nullptr;
}

// A new slot, apart, for `partner` on the pair style's law `law` (its fixed-step record sized, its
// friction block made if `frictional`).
inline ContactSlot& addSlot(AtomContacts& slots, LAMMPS_NS::tagint partner, int law, const FixedStepLaw& kernel,
                            bool frictional) {
  ContactSlot& s = slots.emplace_back();
  s.partner = partner;
  s.law = law;
  s.blocks = ContactBlocks(kernel.memoryLines, frictional);
  return s;
}

// The contact's step at `step` (stepContact), and what the slot keeps of it. LAMMPS evaluates a
// step's forces again at a run's setup: at a step already taken the slot gives the force it
// applied then, and its history is not stepped twice.
template <class Lead, class OnEnd, class OnBeyond>
double stepSlot(ContactSlot& s, const FixedStepLaw& law, LAMMPS_NS::bigint step, double overlap, double rate, double t,
                double h, double decayThreshold, double beyond, Lead&& lead, OnEnd&& onEnd, OnBeyond&& onBeyond) {
  if (s.steppedAt == step) return s.appliedForce;
  s.appliedForce = stepContact(s.status, s.contact, s.history, s.record(), law, overlap, rate, t, h, decayThreshold,
                               beyond, lead, onEnd, onBeyond);
  s.overlap = overlap;
  s.rate = rate;
  s.steppedAt = step;
  return s.appliedForce;
}

}  // namespace fracviz::lammps
