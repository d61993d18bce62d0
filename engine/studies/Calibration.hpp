#pragma once
// Calibration of every normal law from a target collisional time and restitution (the paper's
// Table 1), solved on this engine's own head-on collision, so the coefficients reproduce the
// target here and not only in a separate model. Each law's fit is its own (engine/laws/
// LawCalibration.hpp, named by its registry row); this runs it on the event engine and re-simulates
// the result.
#include "engine/contact/CollisionRecord.hpp"
#include "engine/laws/LawCalibration.hpp"

#include <string_view>
#include <vector>

namespace fracviz {

struct CalibratedLaw : LawFit {
  CollisionRecord check;  // the calibrated law re-simulated on the target's head-on collision
};

// The head-on collision of the target on the event engine, at t_c / 200 (docs/numerics.md).
HeadOnTrial headOnTrial(const CalibrationTarget& target);

// linear1, linear2, Kuwabara-Kono, Walton-Braun, Hertz, fractional (a from e, or a given): the
// laws' fits (their files say how), checked.
CalibratedLaw calibrateLinearOverlapEnd(const CalibrationTarget& target);
CalibratedLaw calibrateLinearForceEnd(const CalibrationTarget& target);
CalibratedLaw calibrateKuwabaraKono(const CalibrationTarget& target);
CalibratedLaw calibrateWaltonBraun(const CalibrationTarget& target);
CalibratedLaw calibrateHertz(const CalibrationTarget& target);
CalibratedLaw calibrateFractional(const CalibrationTarget& target, double stiffness);
CalibratedLaw calibrateFractionalDamping(const CalibrationTarget& target, double stiffness, double conversionDegree);

// The calibration of a law of the registry by its type (its row's fit): linear is linear2 (it ends
// at zero force, as the scenes run it), fractional takes linear2's k (as the paper). hasCalibration:
// the types whose row has a fit; CalibrationError for another.
CalibratedLaw calibrateLaw(std::string_view type, const CalibrationTarget& target);
bool hasCalibration(std::string_view type);

// The five laws of Table 1; the fractional law takes linear2's k unless `fractionalStiffness` > 0.
std::vector<CalibratedLaw> calibrateAll(const CalibrationTarget& target, double fractionalStiffness = 0);

}  // namespace fracviz
