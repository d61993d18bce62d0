#pragma once
// A column study scene (Fig. 5): `"study": "column"` instead of particles and laws. The laws are
// calibrated from one target collisional time and restitution, then thrown as columns of
// np = from..to touching spheres onto a plate; the energy lost (eq48) is the result.
// Format: docs/scenes.md, "Column studies".
#include "engine/studies/ColumnExperiment.hpp"
#include "engine/laws/fractional/ConversionDegreeRule.hpp"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <vector>

namespace fracviz {

class JsonReader;

struct ColumnLawSpec {
  std::string name;
  // A law of the registry that has a calibration (engine/studies/Calibration.hpp: calibrateLaw), or
  // "event-driven" (the hard-sphere line).
  std::string type = "linear";
  bool eventDriven() const { return type == "event-driven"; }
  bool fractional() const { return type == "fractional"; }
  std::optional<double> conversionDegree;  // fractional: a given (c from t_c); absent: a calibrated from e
  ConversionDegreeRule::Kind rule = ConversionDegreeRule::Kind::Constant;
  double slope = 0;                        // derivative rule; default: the base a
  double ceiling = 0.95;
  double elasticBelow = 1e-6;              // event-driven collapse cut-off [m/s]
};

struct ColumnStudySpec {
  ColumnSetup setup;       // count unused: from..to
  int from = 1, to = 30;
  double collisionalTime = 1e-4;
  double restitution = 0.945;
  std::vector<ColumnLawSpec> laws;
};

// Reads the study part of a scene whose "study" is "column" (the caller has read "name",
// "description" and "study"); errors are SceneError with the JSON path.
ColumnStudySpec parseColumnStudy(JsonReader& root);

}  // namespace fracviz
