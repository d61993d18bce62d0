#pragma once
// A contact slot's blocks (lammps/ContactSlots.hpp): the fixed-step memory's record
// (FixedStepLaw::memoryLines cache lines) and, with friction, its SlotFriction, one after the
// other on whole cache lines of one allocation, so that a step finds both at one place and the
// pair style fetches them in one loop.
#include "engine/contact/FixedStepContact.hpp"
#include "engine/contact/FixedStepFriction.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <type_traits>

namespace fracviz::lammps {

// A frictional contact's state (engine/contact/FixedStepFriction.hpp), and what it applied at the
// slot's steppedAt, which a second evaluation of that step applies again, in the same two parts:
// the tangential loads of the pair's pass (force on the first body, torques on both) and, if it was
// held, the held pass's change of the force.
struct SlotFriction {
  StepFriction state;
  Vec3 tangentialForce = Vec3::Zero(), torqueFirst = Vec3::Zero(), torqueSecond = Vec3::Zero();
  Vec3 heldChange = Vec3::Zero();
  bool held = false;
};
// It lives in the lines, which are let go without its destructor.
static_assert(std::is_trivially_destructible_v<SlotFriction>);

class ContactBlocks {
 public:
  ContactBlocks() = default;
  // A zeroed record of `memoryLines` lines, then a SlotFriction if `friction`.
  ContactBlocks(std::size_t memoryLines, bool friction)
      : memoryLines_(static_cast<std::uint32_t>(memoryLines)), friction_(friction) {
    if (lines() == 0) return;
    lines_.reset(new MemoryLine[lines()]());
    if (friction_) new (static_cast<void*>(lines_.get() + memoryLines_)) SlotFriction();
  }

  // The cache lines of both blocks, and the first of them (null without either).
  std::size_t lines() const { return memoryLines_ + (friction_ ? frictionLines : 0); }
  const MemoryLine* firstLine() const { return lines_.get(); }
  FixedStepMemory::Record* record() const {
    return memoryLines_ ? std::launder(reinterpret_cast<FixedStepMemory::Record*>(lines_[0].bytes)) : nullptr;
  }
  SlotFriction* friction() const {
    return friction_ ? std::launder(reinterpret_cast<SlotFriction*>(lines_.get() + memoryLines_)) : nullptr;
  }

 private:
  static constexpr std::size_t frictionLines = (sizeof(SlotFriction) + sizeof(MemoryLine) - 1) / sizeof(MemoryLine);
  std::unique_ptr<MemoryLine[]> lines_;
  std::uint32_t memoryLines_ = 0;
  bool friction_ = false;
};

}  // namespace fracviz::lammps
