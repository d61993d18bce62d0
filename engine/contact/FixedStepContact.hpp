#pragma once
// A contact stepped at one fixed time step, as the packing engine and the LAMMPS pair style step it:
// forces sampled at the step points, each contact's begin and end located inside the step from the
// pair's own drift (engine/events/DriftCrossing.hpp), the normal law evaluated inline (linear), on
// the fixed-step memory's record (fractional, fast memory) or through its NormalLawState. The
// caller keeps the storage (a status byte, a StepContact, a StepHistory and, for the fixed-step
// memory, a record of FixedStepLaw::memoryLines lines per contact) and the bodies.
#include "engine/contact/CollisionRecord.hpp"
#include "engine/contact/ContactLifecycle.hpp"
#include "engine/events/DriftCrossing.hpp"
#include "engine/laws/NormalLaw.hpp"
#include "engine/laws/fractional/FixedStepMemory.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>

namespace fracviz {

class StateWriter;
class StateReader;

// The unit the fixed-step memories' records are laid out in: a record is FixedStepLaw::memoryLines
// of them.
struct alignas(64) MemoryLine {
  std::byte bytes[64];
};

struct FixedStepLaw {
  const NormalLaw* law = nullptr;
  bool linear = false, tension = false;
  double k = 0, c = 0;  // the linear law's, evaluated inline (no virtual call, no state)
  // The fractional law with the fast memory: its collisions' memories on the driver's fixed step,
  // held in the driver's own records (MemoryLine), times eq31's coefficient.
  std::shared_ptr<const FixedStepMemory> fixedStep;
  double coefficient = 0;
  std::size_t memoryLines = 0;  // a record's cache lines (0: no records)
  // The law's own forms, where it offers one (NormalLaw::linearForm, fixedStepForm); else its states.
  FixedStepLaw(const NormalLaw& l, double step) : law(&l), tension(l.allowsTension()) {
    if (const auto form = l.linearForm()) {
      linear = true;
      k = form->stiffness;
      c = form->damping;
    } else if (auto memory = l.fixedStepForm(step)) {
      fixedStep = std::move(memory->memory);
      coefficient = memory->coefficient;
      memoryLines = fixedStep->recordBytes() / sizeof(MemoryLine);
    }
  }
  // True if its collisions keep a NormalLawState (on the heap, prefetched by the sweep).
  bool keepsStates() const { return !linear && !fixedStep; }
};

// A neighbour entry's status, kept apart from its state (StepContact) so that the hot loop reads
// one byte for the common case, a pair that is apart.
enum ContactStatus : std::uint8_t {
  Apart = 0,     // no collision and no residual overlap: the slot's state is unused
  Active = 1,    // a collision in progress
  Residual = 2,  // no collision, but the last one left the pair overlapping (the re-contact rule)
};

// What every step of a collision reads and writes (32 bytes: two slots per cache line).
struct StepContact {
  // Active: the overlap this collision started from (re-contact rule, docs/physics.md). Residual:
  // the overlap the last collision of the pair left.
  double reference = 0;
  double raw = 0;  // the law's value at the last step (eq25's interpolation, eq26's trend)
  double peakForce = 0, peakOverlap = 0;
};

// What only its begin and end read, and the laws' states on the heap (not the linear law, nor the
// fixed-step memory: MemoryLine).
struct StepHistory {
  double beginTime = 0, normalVelocityBegin = 0;
  double minForce = 0;  // written only when the law turns attractive
  std::size_t lawHotBytes = 0;  // law->hotBytes(), here so that a prefetch need not read the state first
  std::unique_ptr<NormalLawState> law;
};

// The law's state of a collision that began at beginTime with normal rate `rate` (clusters count as binary).
inline void startLawState(StepHistory& history, const FixedStepLaw& law, double beginTime, double rate,
                          double reference) {
  history.law = law.law->begin(NormalSample{beginTime, 0.0, rate}, CollisionContext{2, reference});
  history.lawHotBytes = history.law->hotBytes();
}

// A collision begins at t_b (Def. 1), located inside the step. Out of line: the hot loop stays small.
// record: its fixed-step memory (law.fixedStep), else null.
[[gnu::noinline]] inline void beginCollision(std::uint8_t& status, StepContact& c, StepHistory& history,
                                             FixedStepMemory::Record* record, const FixedStepLaw& law,
                                             double beginTime, double rate) {
  // During the drift the relative velocity is constant, so the rate at t is the rate at t_b too.
  status = Active;
  history.beginTime = beginTime;
  history.normalVelocityBegin = rate;
  history.minForce = 0;
  c.peakForce = c.peakOverlap = 0;
  if (law.linear) {
    c.raw = law.c * rate;
  } else {
    c.raw = 0;
    if (record)
      law.fixedStep->begin(*record, NormalSample{beginTime, 0.0, rate});
    else
      startLawState(history, law, beginTime, rate, c.reference);
  }
}

// A collision's record from its slot so far: t_b and the rate there, the reference and the peaks,
// and whether the overlap passed `beyond`, the smaller radius of the two.
inline CollisionRecord recordOf(const StepContact& c, const StepHistory& history, double beyond) {
  return CollisionRecord{.beginTime = history.beginTime,
                         .referenceOverlap = c.reference,
                         .peakForce = c.peakForce,
                         .minForce = history.minForce,
                         .peakOverlap = c.peakOverlap,
                         .beyondRadius = c.peakOverlap > beyond,
                         .normalVelocityBegin = history.normalVelocityBegin};
}

// A collision ends at endTime by `why`: its record (times, criterion, history; the caller's onEnd adds
// the bodies and the outcome), and the slot keeps the residual overlap (re-contact rule).
template <class OnEnd>
[[gnu::noinline]] void endCollision(std::uint8_t& status, StepContact& c, StepHistory& history, EndCriterion why,
                                    double endTime, double overlap, double rate, double raw, double beyond, OnEnd& onEnd) {
  CollisionRecord record = recordOf(c, history, beyond);
  closeRecord(record, why, endTime, overlap, rate);
  record.minForce = std::min(history.minForce, raw);
  history.law.reset();
  c.reference = residualAfter(overlap);
  status = overlap > 0 ? Residual : Apart;
  onEnd(record);
}

// One contact's step at time t (the end of the step [t - h, t]): its begin (Def. 1, past the
// reference), its force, its end (eq24, eq25, eq26). lead(reference) is the time before t at which
// the overlap crossed the reference inside the drift (engine/events/DriftCrossing.hpp). Returns the
// applied normal force (0 once the collision has ended).
// beyond: the smaller radius of the two; onBeyond(overlap) when the collision's overlap first passes it.
template <class Lead, class OnEnd, class OnBeyond>
double stepContact(std::uint8_t& status, StepContact& c, StepHistory& history, FixedStepMemory::Record* record,
                   const FixedStepLaw& law, double overlap, double rate, double t, double h, double decayThreshold,
                   double beyond, Lead&& lead, OnEnd&& onEnd, OnBeyond&& onBeyond) {
  if (status == Apart) c.reference = 0;
  const double zeta = overlap - c.reference;
  if (status != Active) {
    if (zeta <= 0) {
      if (overlap <= 0) status = Apart;  // separated: the residual is forgotten
      return 0;
    }
    beginCollision(status, c, history, record, law, t - lead(c.reference), rate);
  }
  const NormalSample sample{t, zeta, rate};
  // The fixed-step memory commits the sample as it evaluates: a collision that ends here drops it.
  const double raw = law.linear ? law.k * zeta + law.c * rate
                     : record   ? law.coefficient * law.fixedStep->advance(*record, sample, StepSpan{t - h, t})
                                : history.law->force(sample, StepSpan{t - h, t});
  if (zeta <= 0) [[unlikely]] {  // eq24
    endCollision(status, c, history, EndCriterion::OverlapClosed, t - lead(c.reference), overlap, rate, raw, beyond,
                 onEnd);
    return 0;
  }
  if (!law.tension && raw <= 0) [[unlikely]] {  // eq25
    endCollision(status, c, history, EndCriterion::ForceVanished, t - interpolatedCrossing(c.raw, raw, h), overlap,
                 rate, raw, beyond, onEnd);
    return 0;
  }
  if (forceDecayed(raw, c.raw, c.peakForce, decayThreshold, rate, history.normalVelocityBegin)) [[unlikely]] {  // eq26
    endCollision(status, c, history, EndCriterion::ForceDecayed, t, overlap, rate, raw, beyond, onEnd);
    return 0;
  }
  if (law.keepsStates()) history.law->commit(sample);
  const double applied = clippedForce(law.tension, raw);  // eq31 (zeta > 0 here)
  c.raw = raw;
  if (overlap > beyond && c.peakOverlap <= beyond) [[unlikely]] onBeyond(overlap);
  trackPeaks(c.peakForce, history.minForce, c.peakOverlap, applied, raw, overlap);
  return applied;
}

// Checkpoints (engine/core/StateArchive.hpp): a contact that holds a state (Active or Residual),
// its status, its slot and history and, Active, its law's history (record: its fixed-step memory's,
// else null). restoreStepContact throws StateArchiveError where the saved contact does not fit `law`.
void saveStepContact(StateWriter& out, std::uint8_t status, const StepContact& c, const StepHistory& h,
                     const FixedStepLaw& law, const FixedStepMemory::Record* record);
void restoreStepContact(StateReader& in, std::uint8_t& status, StepContact& c, StepHistory& h, const FixedStepLaw& law,
                        FixedStepMemory::Record* record);

}  // namespace fracviz
