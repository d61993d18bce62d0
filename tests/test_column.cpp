// The column of Fig. 5: energy lost (eq48) by np touching spheres thrown onto a plate, for the
// calibrated laws, the fractional law with a constant and a cluster-dependent a, and event-driven.
#include "engine/studies/Calibration.hpp"
#include "engine/studies/ColumnExperiment.hpp"
#include "engine/laws/fractional/FractionalLaw.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>
#include <map>

using namespace fracviz;

namespace {
// t_c = 1e-4 s, e = 0.945, for pairs (m_eff = m/2) and for the plate (m_eff = m).
struct Calibrated {
  std::vector<CalibratedLaw> pair, plate;
  Calibrated()
      : pair(calibrateAll(CalibrationTarget{1.41e-5 / 2, 0.5, 1e-4, 0.945, false})),
        plate(calibrateAll(CalibrationTarget{1.41e-5, 0.5, 1e-4, 0.945, true})) {}
  const CalibratedLaw& of(const std::vector<CalibratedLaw>& all, const std::string& name) const {
    return *std::find_if(all.begin(), all.end(), [&](const CalibratedLaw& l) { return l.name == name; });
  }
  // The fractional law at a given a (k of linear2, c from t_c), optionally with a rule for a(nc).
  std::shared_ptr<const NormalLaw> fractional(bool plateContact, ConversionDegreeRule rule) const {
    const auto& all = plateContact ? plate : pair;
    const double k = of(all, "linear2").coefficient("k");
    const CalibratedLaw fixed = calibrateFractionalDamping(
        CalibrationTarget{plateContact ? 1.41e-5 : 1.41e-5 / 2, 0.5, 1e-4, 0.945, plateContact}, k, rule.base);
    return std::make_shared<FractionalLaw>(k, fixed.coefficient("c"), rule);
  }
};

const Calibrated& calibrated() {
  static const Calibrated c;
  return c;
}

double lost(int np, std::shared_ptr<const NormalLaw> spheres, std::shared_ptr<const NormalLaw> plate) {
  ColumnSetup s;
  s.count = np;
  const ColumnOutcome o = runColumn(s, std::move(spheres), std::move(plate));
  REQUIRE(o.settled);
  return o.energyLost;
}

double eventDriven(int np) {
  ColumnSetup s;
  s.count = np;
  return runColumnEventDriven(s, 0.945, 0.945, 1e-6).energyLost;
}

double lostBy(const std::string& law, int np) {
  const Calibrated& c = calibrated();
  return lost(np, c.of(c.pair, law).law, c.of(c.plate, law).law);
}
}  // namespace

TEST_CASE("column np = 1: every law calibrated to e = 0.945 loses 1 - e^2 = 0.1070 within 1 %") {
  for (const char* law : {"linear2", "non-linear", "hysteretic", "fractional"}) {
    INFO(law);
    CHECK(lostBy(law, 1) == Approx(1 - 0.945 * 0.945).epsilon(0.01));
  }
  CHECK(eventDriven(1) == Approx(1 - 0.945 * 0.945).epsilon(1e-12));
  // The paper's constant a = 0.0258 has its own restitution e(0.0258) = 0.9515 in this engine.
  const auto a0258 = ConversionDegreeRule::constant(0.0258);
  const double e = calibrateFractionalDamping(CalibrationTarget{1.41e-5, 0.5, 1e-4, 0.945, true}, 13600, 0.0258)
                       .check.restitution();
  CHECK(e == Approx(0.9515).epsilon(1e-3));
  CHECK(lost(1, calibrated().fractional(false, a0258), calibrated().fractional(true, a0258)) ==
        Approx(1 - e * e).epsilon(0.01));
}

TEST_CASE("column: the detachment effect, soft laws lose clearly less energy than event-driven for np >= 5") {
  for (int np : {5, 10}) {
    const double hard = eventDriven(np);
    for (const char* law : {"linear2", "non-linear", "hysteretic"}) {
      const double soft = lostBy(law, np);
      INFO("np = " << np << ", " << law << ": " << soft << " vs event-driven " << hard);
      CHECK(hard - soft > 0.25);
      WARN("column np = " << np << " " << law << " loses " << soft << ", event-driven " << hard);
    }
  }
}

TEST_CASE("column: a(nc) by the derivative reading lies closer to event-driven than constant a, the scale reading does not") {
  const double base = 0.0258;
  const Calibrated& c = calibrated();
  const ConversionDegreeRule constant = ConversionDegreeRule::constant(base);
  const ConversionDegreeRule derivative{ConversionDegreeRule::Kind::Derivative, base, base, 0.95};
  const ConversionDegreeRule scale{ConversionDegreeRule::Kind::Scale, base, 0, 0.95};
  std::vector<double> hardByNp, derivativeByNp, fixedByNp;
  for (int np : {10, 20}) {
    const double hard = eventDriven(np);
    const double fixed = lost(np, c.fractional(false, constant), c.fractional(true, constant));
    const double byDerivative = lost(np, c.fractional(false, derivative), c.fractional(true, derivative));
    const double byScale = lost(np, c.fractional(false, scale), c.fractional(true, scale));
    WARN("column np = " << np << ": event-driven " << hard << ", fractional constant a " << fixed
                        << ", a(nc) derivative " << byDerivative << ", a(nc) scale " << byScale);
    CHECK(std::abs(byDerivative - hard) < std::abs(fixed - hard));
    CHECK(std::abs(byDerivative - hard) < 0.5 * std::abs(fixed - hard));
    CHECK(std::abs(byScale - hard) > std::abs(fixed - hard) - 0.02);  // no better than constant a
    hardByNp.push_back(hard);
    derivativeByNp.push_back(byDerivative);
    fixedByNp.push_back(fixed);
  }
  // Fig. 5's curve rises towards event-driven: from np = 10 to 20 by as much as event-driven's
  // (measured 0.244 against 0.228), where constant a hardly rises (0.010).
  const double hardRise = hardByNp[1] - hardByNp[0];
  CHECK(derivativeByNp[1] - derivativeByNp[0] > 0.9 * hardRise);
  CHECK(fixedByNp[1] - fixedByNp[0] < 0.1 * hardRise);
}
