#include "app/ColumnStudyRun.hpp"

#include "app/ProgressBar.hpp"
#include "engine/studies/Calibration.hpp"
#include "engine/laws/fractional/FractionalLaw.hpp"
#include "results/AtomicFile.hpp"
#include "results/BuildInfo.hpp"
#include "results/CsvNumber.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

namespace fracviz {
namespace {

// A study law made concrete: calibrated for sphere pairs (m_eff = m/2) and for the plate (m_eff = m).
struct PreparedLaw {
  const ColumnLawSpec* spec = nullptr;
  CalibratedLaw pair, plate;  // unused for event-driven
};

CalibratedLaw calibrateFor(const ColumnLawSpec& law, const CalibrationTarget& target) {
  if (law.eventDriven()) return {};
  if (!law.fractional()) return calibrateLaw(law.type, target);
  // The paper fixes k to the linear2 value; a given: c from t_c; a absent: a from e, then c.
  const double k = calibrateLinearForceEnd(target).coefficient("k");
  CalibratedLaw calibrated = law.conversionDegree ? calibrateFractionalDamping(target, k, *law.conversionDegree)
                                                  : calibrateFractional(target, k);
  if (law.rule != ConversionDegreeRule::Kind::Constant) {
    const double base = calibrated.coefficient("a");
    const ConversionDegreeRule rule{law.rule, base, law.slope < 0 ? base : law.slope, law.ceiling};
    calibrated.law = std::make_shared<FractionalLaw>(k, calibrated.coefficient("c"), rule);
    calibrated.name = "fractional a(nc) " + std::string(toString(law.rule));
  }
  return calibrated;
}

nlohmann::json coefficientsOf(const CalibratedLaw& law) {
  nlohmann::json out = nlohmann::json::object();
  for (const Coefficient& c : law.coefficients) out[c.name] = c.value;
  out["check_collisional_time"] = law.check.collisionalTime();
  out["check_restitution"] = law.check.restitution();
  return out;
}

void writeCalibration(const std::filesystem::path& file, const std::vector<PreparedLaw>& laws, const ColumnStudySpec& s) {
  AtomicFile out(file);
  out.stream() << "law,contact,coefficient,value,unit,check_collisional_time,check_restitution\n";
  for (const PreparedLaw& law : laws) {
    if (law.spec->eventDriven()) {
      std::string line = law.spec->name + ",both,e,";
      appendNumber(line, s.restitution);
      out.stream() << line << ",1,,\n";
      continue;
    }
    for (const auto& [contact, calibrated] : {std::pair{"pair", &law.pair}, std::pair{"plate", &law.plate}})
      for (const Coefficient& c : calibrated->coefficients) {
        std::string line = law.spec->name + "," + contact + "," + c.name + ",";
        appendNumber(line, c.value);
        line += "," + c.unit + ",";
        appendNumber(line, calibrated->check.collisionalTime());
        line += ",";
        appendNumber(line, calibrated->check.restitution());
        out.stream() << line << '\n';
      }
  }
  out.commit();
}
}  // namespace

RunResult runColumnStudy(const std::string& sceneName, const ColumnStudySpec& study, const RunOptions& options,
                         std::ostream& report) {
  const double m = study.setup.mass, v0 = study.setup.speed;
  const CalibrationTarget pairTarget{m / 2, v0, study.collisionalTime, study.restitution, false};
  const CalibrationTarget plateTarget{m, v0, study.collisionalTime, study.restitution, true};
  std::vector<PreparedLaw> laws;
  for (const ColumnLawSpec& spec : study.laws) {
    try {
      laws.push_back(PreparedLaw{&spec, calibrateFor(spec, pairTarget), calibrateFor(spec, plateTarget)});
    } catch (const CalibrationError& e) {
      throw std::runtime_error("law " + spec.name + ": calibration failed: " + e.what());
    }
  }
  writeCalibration(options.outputDir / "calibration.csv", laws, study);

  nlohmann::json summary{{"scene", sceneName},
                         {"version", options.version},
                         {"build", buildDescription()},
                         {"study", "column"},
                         {"target", {{"collisional_time", study.collisionalTime}, {"restitution", study.restitution}}},
                         {"laws", nlohmann::json::array()}};
  std::string rows = "law,np,energy_lost,collisions,largest_cluster,settle_time,settled\n";
  ProgressBar bar(ProgressBar::wanted(options.quiet));
  const int perLaw = study.to - study.from + 1;
  const double total = static_cast<double>(perLaw) * static_cast<double>(laws.size());
  int done = 0;
  RunResult result;
  const StopRequest stopRequested = [&options] { return options.stopRequested(); };
  for (const PreparedLaw& law : laws) {
    nlohmann::json entry{{"name", law.spec->name}, {"type", law.spec->type}};
    if (!law.spec->eventDriven()) {
      entry["pair"] = coefficientsOf(law.pair);
      entry["plate"] = coefficientsOf(law.plate);
    }
    nlohmann::json lost = nlohmann::json::array();
    for (int np = study.from; np <= study.to; ++np) {
      if (stopRequested()) {
        result = RunResult{false, law.spec->name, static_cast<double>(np)};
        break;
      }
      bar.update(done / total, law.spec->name + " np = " + std::to_string(np), std::nan(""));
      ColumnSetup setup = study.setup;
      setup.count = np;
      ColumnOutcome o;
      try {
        o = law.spec->eventDriven()
                ? runColumnEventDriven(setup, study.restitution, study.restitution, law.spec->elasticBelow, stopRequested)
                : runColumn(setup, law.pair.law, law.plate.law, stopRequested);
      } catch (const std::exception& e) {
        throw std::runtime_error("law " + law.spec->name + ", np = " + std::to_string(np) + ": " + e.what());
      }
      if (o.stopped) {  // a column cut short has no energy lost to report: not listed
        result = RunResult{false, law.spec->name, static_cast<double>(np)};
        break;
      }
      std::string line = law.spec->name + "," + std::to_string(np) + ",";
      appendNumber(line, o.energyLost);
      line += ',';
      line += std::to_string(o.collisions);
      line += ',';
      line += std::to_string(o.largestCluster);
      line += ',';
      appendNumber(line, o.settleTime);
      rows += line + (o.settled ? ",1\n" : ",0\n");
      lost.push_back(o.settled ? nlohmann::json(o.energyLost) : nlohmann::json());
      ++done;
    }
    entry["energy_lost"] = lost;
    summary["laws"].push_back(entry);
    if (!result.complete) break;
    if (!options.quiet) {
      bar.clear();
      report << law.spec->name << ": np = " << study.from << ".." << study.to << ", energy lost "
             << lost.front() << " .. " << lost.back() << std::endl;
    }
  }
  AtomicFile csv(options.outputDir / "energy_lost.csv");
  csv.stream() << rows;
  csv.commit();
  summary["complete"] = result.complete;
  AtomicFile json(options.outputDir / "summary.json");
  json.stream() << summary.dump(2) << '\n';
  json.commit();
  bar.clear();
  return result;
}

}  // namespace fracviz
