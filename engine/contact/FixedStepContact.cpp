#include "engine/contact/FixedStepContact.hpp"

#include "engine/core/StateArchive.hpp"

namespace fracviz {

void saveStepContact(StateWriter& out, std::uint8_t status, const StepContact& c, const StepHistory& h,
                     const FixedStepLaw& law, const FixedStepMemory::Record* record) {
  out.putInt(status);
  for (double v : {c.reference, c.raw, c.peakForce, c.peakOverlap}) out.putDouble(v);
  for (double v : {h.beginTime, h.normalVelocityBegin, h.minForce}) out.putDouble(v);
  if (status != Active) record = nullptr;
  out.putBool(h.law != nullptr || record != nullptr);
  if (record) law.fixedStep->save(*record, out);
  if (h.law) h.law->save(out);
}

void restoreStepContact(StateReader& in, std::uint8_t& status, StepContact& c, StepHistory& h, const FixedStepLaw& law,
                        FixedStepMemory::Record* record) {
  status = static_cast<std::uint8_t>(in.getInt(Active, Residual, "a contact status"));
  for (double* v : {&c.reference, &c.raw, &c.peakForce, &c.peakOverlap}) *v = in.getDouble();
  for (double* v : {&h.beginTime, &h.normalVelocityBegin, &h.minForce}) *v = in.getDouble();
  if (in.getBool() != (status == Active && !law.linear))
    throw StateArchiveError("the engine state's contact histories do not fit the scene's laws");
  if (status != Active || law.linear) return;
  if (record) {
    law.fixedStep->restore(*record, in);
  } else {  // as beginCollision, then its history
    startLawState(h, law, h.beginTime, h.normalVelocityBegin, c.reference);
    h.law->restore(in);
  }
}

}  // namespace fracviz
