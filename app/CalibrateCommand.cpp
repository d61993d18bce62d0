#include "app/CalibrateCommand.hpp"

#include "engine/core/NumberText.hpp"
#include "engine/studies/Calibration.hpp"
#include "results/AtomicFile.hpp"
#include "results/CsvNumber.hpp"
#include "results/OwnFile.hpp"

#include <cmath>
#include <cstdio>
#include <istream>
#include <limits>
#include <stdexcept>
#include <string>

namespace fracviz {

namespace {

// The first line of every CSV fracviz calibrate writes: a file there is replaced only if it starts
// with it, since fracviz destroys no file it did not write.
constexpr const char* csvHeader = "law,coefficient,value,unit,collisional_time,restitution";

// Why `file` may not be written as --csv, or "" if it may: nothing is there, or a regular file
// whose first line is csvHeader. A link, FIFO, device or directory is refused.
std::string csvTargetProblem(const std::filesystem::path& file) {
  try {
    expectFileOrNothing(file);
    std::error_code ec;
    if (std::filesystem::symlink_status(file, ec).type() == std::filesystem::file_type::not_found) return {};
    DescriptorStream existing(readOwnFile(file), std::ios::in);
    std::string first;
    std::getline(existing.in(), first);
    if (first != csvHeader)
      return file.string() + " exists and was not written by fracviz calibrate (its first line is not \"" + csvHeader +
             "\"); choose another file or move it away";
    return {};
  } catch (const std::runtime_error& e) {
    return e.what();
  }
}

// A number in (low, high), or above `low` if high is infinite: else the message names the range
// and the value as given (CLI11's own range check prints the largest double in full).
CLI::Validator within(double low, double high, const std::string& unit) {
  const bool open = std::isinf(high);
  const std::string range = open ? "> " + formatNumber(low) : "in (" + formatNumber(low) + ", " + formatNumber(high) + ")";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double value = 0;
        std::size_t used = 0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == text.size() && used > 0 && std::isfinite(value) && value > low && value < high) return {};
        return "must be " + range + (unit.empty() ? "" : " " + unit) + ", got " + text;
      },
      open ? "X>" + formatNumber(low) : "X in (" + formatNumber(low) + "," + formatNumber(high) + ")");
}

}  // namespace

CLI::App* addCalibrateCommand(CLI::App& app, CalibrateOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Coefficients of every normal law from a target collisional time and restitution (the paper's Table 1),\n"
      "solved on this engine's own head-on collision and re-simulated. Defaults: Table 1's experiment.");
  constexpr double unbounded = std::numeric_limits<double>::infinity();
  // Checked as given, before anything is calibrated: each flag names its own range.
  cmd->add_option("--mass", o.mass, "effective mass m_eff [kg] (two spheres: m/2; with --wall: the sphere's mass)")
      ->capture_default_str()->check(within(0, unbounded, "kg"));
  cmd->add_option("--speed", o.speed, "impact speed [m/s]")->capture_default_str()->check(within(0, unbounded, "m/s"));
  cmd->add_option("--time", o.time, "target collisional time t_c [s]")->capture_default_str()->check(within(0, unbounded, "s"));
  cmd->add_option("--restitution", o.restitution, "target restitution e, in (0, 1)")
      ->capture_default_str()->check(within(0, 1, ""));
  cmd->add_flag("--wall", o.wall, "a sphere against a wall (infinite mass) instead of two spheres");
  cmd->add_option("--k", o.stiffness, "the fractional law's k [kg/s^2] (default: linear2's k, as the paper)")
      ->check(within(0, unbounded, "kg/s^2"));
  cmd->add_option("--a", o.conversionDegree, "the fractional law's a, in (0, 1), given: only c is fitted (to t_c)")
      ->check(within(0, 1, ""));
  cmd->add_option("--csv", o.csv,
                  "also write the table as CSV to this file: a new file, or one fracviz calibrate wrote (its first\n"
                  "line is the CSV header), which is replaced; a link, FIFO, device, directory or other file is refused")
      ->check(CLI::Validator([](std::string& file) { return csvTargetProblem(file); }, "FILE"));
  // Its own footer, not the run's (which a subcommand inherits): what it writes and its exit codes.
  cmd->footer("\nWrites only stdout, and FILE with --csv. docs/scenes.md, \"Calibration on the command line\".\n"
              "Exit codes: 0 success; 1 the CSV could not be written; 2 a bad value (the flag is named) or a\n"
              "target no law reaches.");
  return cmd;
}

void runCalibrate(const CalibrateOptions& o, std::ostream& out) {
  const CalibrationTarget target{o.mass, o.speed, o.time, o.restitution, o.wall};
  std::vector<CalibratedLaw> laws = calibrateAll(target, o.stiffness);
  if (o.conversionDegree) {
    const double k = o.stiffness > 0 ? o.stiffness : laws[1].coefficient("k");
    laws.back() = calibrateFractionalDamping(target, k, *o.conversionDegree);
  }
  laws.push_back(calibrateHertz(target));  // beyond the paper's Table 1
  char line[256];
  std::snprintf(line, sizeof line, "target: m_eff = %g kg, v0 = %g m/s, t_c = %g s, e = %g (%s)\n", o.mass, o.speed,
                o.time, o.restitution, o.wall ? "sphere against a wall" : "two spheres");
  out << line << "\n";
  std::snprintf(line, sizeof line, "%-12s %-58s %-13s %s\n", "law", "coefficients", "t_c [s]", "e   (re-simulated)");
  out << line;
  for (const CalibratedLaw& law : laws) {
    std::string coefficients;
    for (const Coefficient& c : law.coefficients) {
      char one[96];
      std::snprintf(one, sizeof one, "%s%s = %.6g %s", coefficients.empty() ? "" : ", ", c.name.c_str(), c.value,
                    c.unit == "1" ? "" : c.unit.c_str());
      coefficients += one;
    }
    std::snprintf(line, sizeof line, "%-12s %-58s %-13.6e %.6f\n", law.name.c_str(), coefficients.c_str(),
                  law.check.collisionalTime(), law.check.restitution());
    out << line;
  }
  if (o.conversionDegree)
    out << "\n(fractional: a given, so only t_c is matched; its restitution is e(a) above)\n";

  if (o.csv.empty()) return;
  // Checked again: the file may have changed while the laws were calibrated.
  if (const std::string problem = csvTargetProblem(o.csv); !problem.empty()) throw std::runtime_error(problem);
  AtomicFile csv(o.csv);
  csv.stream() << csvHeader << '\n';
  for (const CalibratedLaw& law : laws)
    for (const Coefficient& c : law.coefficients) {
      std::string row = law.name + "," + c.name + ",";
      appendNumber(row, c.value);
      row += "," + c.unit + ",";
      appendNumber(row, law.check.collisionalTime());
      row += ",";
      appendNumber(row, law.check.restitution());
      csv.stream() << row << '\n';
    }
  csv.commit();
}

}  // namespace fracviz
