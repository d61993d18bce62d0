#pragma once
// `fracviz calibrate`: every law's coefficients from a target collisional time and restitution,
// solved on the engine's head-on collision and re-simulated, printed as a table shaped like the
// paper's Table 1 (and optionally written as CSV).
#include <CLI/CLI.hpp>

#include <filesystem>
#include <optional>
#include <ostream>

namespace fracviz {

struct CalibrateOptions {
  double mass = 7.06858e-6;  // effective mass; the sphere's mass with --wall
  double speed = 0.5;
  double time = 1e-4;
  double restitution = 0.5;
  bool wall = false;
  double stiffness = 0;                  // fractional k; 0: linear2's k
  std::optional<double> conversionDegree;  // fractional a given: c from t_c only
  std::filesystem::path csv;
};

CLI::App* addCalibrateCommand(CLI::App& app, CalibrateOptions& options);

// Throws CalibrationError for a target no law reaches; std::runtime_error if the CSV cannot be written.
void runCalibrate(const CalibrateOptions& options, std::ostream& out);

}  // namespace fracviz
