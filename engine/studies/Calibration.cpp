#include "engine/studies/Calibration.hpp"

#include "engine/laws/HertzLaw.hpp"
#include "engine/laws/KuwabaraKonoLaw.hpp"
#include "engine/laws/LawRegistry.hpp"
#include "engine/laws/LinearLaw.hpp"
#include "engine/laws/WaltonBraunLaw.hpp"
#include "engine/laws/fractional/FractionalLaw.hpp"
#include "engine/studies/HeadOnCollision.hpp"

#include <string>

namespace fracviz {
namespace {

constexpr int kStepsPerCollision = 200;  // the experiment's step: t_c / 200 (docs/numerics.md)

CollisionRecord simulate(const CalibrationTarget& t, std::shared_ptr<const NormalLaw> law) {
  HeadOn setup;
  setup.effectiveMass = t.effectiveMass;
  setup.impactSpeed = t.impactSpeed;
  setup.withWall = t.withWall;
  setup.timeStep = t.collisionalTime / kStepsPerCollision;
  setup.gap = 0.123 * setup.timeStep * t.impactSpeed;  // begin inside the first step
  const CollisionRecord r = collideHeadOn(setup, std::move(law), 100 * t.collisionalTime);
  if (r.end == EndCriterion::Unfinished)
    throw CalibrationError("the collision did not end within 100 t_c: no coefficient of this law reaches the target");
  return r;
}

CalibratedLaw checked(const CalibrationTarget& t, LawFit fit) {
  CalibratedLaw out{std::move(fit), {}};
  out.check = simulate(t, out.law);
  return out;
}

}  // namespace

HeadOnTrial headOnTrial(const CalibrationTarget& target) {
  return [target](std::shared_ptr<const NormalLaw> law) {
    const CollisionRecord r = simulate(target, std::move(law));
    return TrialCollision{r.collisionalTime(), r.restitution()};
  };
}

CalibratedLaw calibrateLinearOverlapEnd(const CalibrationTarget& t) { return checked(t, fitLinearOverlapEnd(t)); }

CalibratedLaw calibrateLinearForceEnd(const CalibrationTarget& t) {
  return checked(t, fitLinearForceEnd(t, headOnTrial(t)));
}

CalibratedLaw calibrateKuwabaraKono(const CalibrationTarget& t) {
  return checked(t, fitKuwabaraKono(t, headOnTrial(t)));
}

CalibratedLaw calibrateWaltonBraun(const CalibrationTarget& t) { return checked(t, fitWaltonBraun(t)); }

CalibratedLaw calibrateHertz(const CalibrationTarget& t) { return checked(t, fitHertz(t, headOnTrial(t))); }

CalibratedLaw calibrateFractional(const CalibrationTarget& t, double k) {
  return checked(t, fitFractional(t, headOnTrial(t), k));
}

CalibratedLaw calibrateFractionalDamping(const CalibrationTarget& t, double k, double a) {
  return checked(t, fitFractionalDamping(t, headOnTrial(t), k, a));
}

CalibratedLaw calibrateLaw(std::string_view type, const CalibrationTarget& t) {
  const LawSpec* spec = findLaw(type);
  if (!spec || !spec->calibrate)
    throw CalibrationError("the law " + std::string(type) + " has no calibration from t_c and e");
  return checked(t, spec->calibrate(t, headOnTrial(t)));
}

bool hasCalibration(std::string_view type) {
  const LawSpec* spec = findLaw(type);
  return spec && spec->calibrate;
}

std::vector<CalibratedLaw> calibrateAll(const CalibrationTarget& t, double fractionalStiffness) {
  std::vector<CalibratedLaw> laws;
  laws.push_back(calibrateLinearOverlapEnd(t));
  laws.push_back(calibrateLinearForceEnd(t));
  laws.push_back(calibrateKuwabaraKono(t));
  laws.push_back(calibrateWaltonBraun(t));
  const double k = fractionalStiffness > 0 ? fractionalStiffness : laws[1].coefficient("k");
  laws.push_back(calibrateFractional(t, k));
  return laws;
}

}  // namespace fracviz
