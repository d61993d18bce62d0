// fracviz-lammps against fracviz: the same scenes through pair_style fractional, on 1 and 2 MPI
// ranks, give the packing engine's collisions; a contact keeps its memory when an atom changes rank
// mid-collision and across a restart.
#include "tests/RunFracviz.hpp"
#include "tests/TempDir.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <map>
#include <nlohmann/json.hpp>

namespace {

using namespace fracviz_test;

// The law of the tests' pairs, and the frictional pair's friction.
const std::string pairLaw = "fractional k 5225 c 0.297 a 0.3197";
const std::string pairFriction = " friction staticCoefficient 0.5 dynamicCoefficient 0.4";

// Runs fracviz-lammps on `ranks` MPI ranks with `args`, in `cwd`.
Outcome lammps(int ranks, const std::vector<std::string>& args, const fs::path& cwd) {
  std::ostringstream command;
  command << "cd " << quoted(cwd.string()) << " && " << quoted(FRACVIZ_MPIEXEC)
          << " --allow-run-as-root --oversubscribe -np " << ranks << ' ' << quoted(FRACVIZ_LAMMPS_EXE);
  for (const std::string& a : args) command << ' ' << quoted(a);
  command << " >stdout.txt 2>stderr.txt </dev/null";
  const int status = std::system(command.str().c_str());
  Outcome o;
  o.exitCode = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  o.out = slurp(cwd / "stdout.txt");
  o.err = slurp(cwd / "stderr.txt");
  return o;
}

// collisions.csv as rows of named cells.
std::vector<std::map<std::string, std::string>> collisions(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = csvFields(line);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = csvFields(line);
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < cells.size(); ++k) row[header[k]] = cells[k];
    rows.push_back(row);
  }
  return rows;
}

double number(const std::map<std::string, std::string>& row, const std::string& key) { return std::stod(row.at(key)); }

double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(a), std::abs(b)); }

using Rows = std::vector<std::map<std::string, std::string>>;

// DIR/in.continue: the pair's run continued from DIR/mid.restart for `steps` steps, with the pair
// law `coeff` (LAMMPS saves neither the pair style nor its coefficients), its collisions logged to
// continued.csv and, with `dump`, sphere loads to continued.txt.
void writeContinuation(const fs::path& dir, const std::string& coeff, bool dump, int steps) {
  std::ofstream in(dir / "in.continue");
  in << "newton off\nread_restart mid.restart\ncomm_modify vel yes\n"
     << "pair_style fractional horizon 4e-4 log continued.csv\npair_coeff * * " << coeff << "\n"
     << "neighbor 0.0006 bin\nneigh_modify delay 0 every 1 check no\nfix integrate all nve/sphere\ntimestep 2e-6\n";
  if (dump)
    in << "dump loads all custom 1 continued.txt id x fx fy fz tqx tqy tqz\ndump_modify loads sort id format float %.17g\n";
  in << "run " << steps << "\n";
}

// scenes/NAME.json (its `variant`, if one is given) exported to `dir` and run there on `ranks`
// ranks: its collisions.csv.
Rows exportedRun(const std::string& name, const std::string& variant, int ranks, const fs::path& dir, const fs::path& cwd) {
  std::vector<std::string> args{"export-lammps", (fs::path(FRACVIZ_SOURCE_DIR) / "scenes" / (name + ".json")).string(),
                                "-o", dir.string()};
  if (!variant.empty()) args.insert(args.end(), {"--variant", variant});
  REQUIRE(fracviz(args, cwd).exitCode == 0);
  const Outcome run = lammps(ranks, {"-in", "in.lmp", "-log", "none"}, dir);
  INFO(run.err);
  REQUIRE(run.exitCode == 0);
  return collisions(dir / "collisions.csv");
}

// Row by row: the `same` cells equal, the `close` ones within `tolerance` relative.
void checkCollisions(const Rows& got, const Rows& expected, std::initializer_list<const char*> same,
                     std::initializer_list<const char*> close, double tolerance) {
  REQUIRE(got.size() == expected.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    INFO("collision " << k + 1);
    for (const char* key : same) CHECK(got[k].at(key) == expected[k].at(key));
    for (const char* key : close) CHECK(relative(number(got[k], key), number(expected[k], key)) <= tolerance);
  }
}

// A scene of scenes/ on the packing engine (the event engine steps differently), without figures
// and with one frame.
fs::path packingScene(const fs::path& dir, const std::string& name = "two_particle") {
  std::ifstream in(fs::path(FRACVIZ_SOURCE_DIR) / "scenes" / (name + ".json"));
  nlohmann::json scene = nlohmann::json::parse(in);
  scene["engine"] = {{"type", "packing"}};
  scene.erase("figures");
  scene["output"] = {{"every", 1000000}};
  const fs::path file = dir / (name + "_packing.json");
  std::ofstream(file) << scene.dump();
  return file;
}

}  // namespace

TEST_CASE("Table 1's collisions through LAMMPS on 1 and 2 ranks are the packing engine's, to 1e-9 in t_c and e",
          "[lammps]") {
  TempDir tmp;
  const fs::path scene = packingScene(tmp.path());
  for (const std::string variant :
       {"table1_linear1", "table1_linear2", "table1_nonlinear", "table1_hysteretic", "table1_fractional"}) {
    INFO(variant);
    const fs::path packing = tmp.path() / ("packing_" + variant);
    REQUIRE(fracviz({scene.string(), "--variant", variant, "-o", packing.string(), "--quiet"}, tmp.path()).exitCode == 0);
    const auto expected = collisions(packing / variant / "collisions.csv");
    REQUIRE(expected.size() == 1);
    for (int ranks : {1, 2}) {
      INFO("ranks " << ranks);
      const fs::path dir = tmp.path() / (variant + "_" + std::to_string(ranks));
      const Outcome exported =
          fracviz({"export-lammps", (fs::path(FRACVIZ_SOURCE_DIR) / "scenes/two_particle.json").string(), "--variant",
                   variant, "-o", dir.string()},
                  tmp.path());
      REQUIRE(exported.exitCode == 0);
      const Outcome run = lammps(ranks, {"-in", "in.lmp", "-log", "none"}, dir);
      INFO(run.err);
      REQUIRE(run.exitCode == 0);
      const auto got = collisions(dir / "collisions.csv");
      REQUIRE(got.size() == 1);
      CHECK(got[0].at("end_criterion") == expected[0].at("end_criterion"));
      CHECK(relative(number(got[0], "collisional_time"), number(expected[0], "collisional_time")) <= 1e-9);
      CHECK(relative(number(got[0], "restitution"), number(expected[0], "restitution")) <= 1e-9);
      CHECK(relative(number(got[0], "peak_force"), number(expected[0], "peak_force")) <= 1e-9);
    }
  }
}

TEST_CASE("box3d exported and run on 1 and 2 ranks: the packing engine's collisions, walls and gravity included",
          "[lammps]") {
  TempDir tmp;
  const fs::path packing = tmp.path() / "packing";
  REQUIRE(fracviz({packingScene(tmp.path(), "box3d").string(), "-o", packing.string(), "--quiet"}, tmp.path()).exitCode == 0);
  const auto expected = collisions(packing / "base" / "collisions.csv");
  REQUIRE(expected.size() > 30);
  for (int ranks : {1, 2}) {
    INFO("ranks " << ranks);
    // Gravity is summed into the force in another order than the packing engine's (m g + F
    // against g + F / m): the last bits differ, nothing more.
    checkCollisions(exportedRun("box3d", "", ranks, tmp.path() / std::to_string(ranks), tmp.path()), expected,
                    {"first", "second", "with_wall", "end_criterion", "outcome"},
                    {"t_begin", "collisional_time", "peak_force", "restitution"}, 1e-9);
  }
}

TEST_CASE("The five-particle scene, friction included, exported and run on 1 and 2 ranks: the packing engine's "
          "collisions",
          "[lammps][friction]") {
  // Figs. 6-8: five frictional collisions overlapping in time, with stick-slip switching all
  // through them and several held contacts on sphere 1 at once. Measured: both rank counts give the
  // same bits; against the packing engine the durations agree to 2e-15 (a = 0.01) and 9e-12 (a = 0.97).
  TempDir tmp;
  const fs::path scene = packingScene(tmp.path(), "five_particle");
  for (const std::string variant : {"a=0.01", "a=0.97"}) {
    INFO(variant);
    const fs::path packing = tmp.path() / ("packing_" + variant);
    REQUIRE(fracviz({scene.string(), "--variant", variant, "-o", packing.string(), "--quiet"}, tmp.path()).exitCode == 0);
    const Rows expected = collisions(packing / variant / "collisions.csv");
    REQUIRE(expected.size() == 5);
    Rows byRanks[2];
    for (int ranks : {1, 2}) {
      INFO("ranks " << ranks);
      const fs::path dir = tmp.path() / (variant + "_" + std::to_string(ranks));
      byRanks[ranks - 1] = exportedRun("five_particle", variant, ranks, dir, tmp.path());
      CHECK_THAT(slurp(dir / "in.lmp"), Catch::Contains(" friction ") && Catch::Contains("staticCoefficient 0.5"));
      checkCollisions(byRanks[ranks - 1], expected, {"first", "second", "end_criterion", "outcome"},
                      {"t_begin", "collisional_time", "peak_force"}, 1e-9);
    }
    CHECK(byRanks[1] == byRanks[0]);
  }
}

namespace {

// Two spheres of the two-particle scene colliding head on while both drift at 1 m/s along x, in a
// fixed box split into two ranks at x = 0: sphere 1 starts at x = -60 um and crosses to the other
// rank about 60 us in, in the middle of its 100 us collision. The list is rebuilt every step, so
// the atom moves at the step it crosses. The fractional law's memory: a lost history would change
// the force at once.
void writeDriftingPair(const fs::path& dir, const std::string& extra) {
  const double r = 0.003, m = 1.413716e-5, density = m / (4.0 / 3.0 * M_PI * r * r * r);
  std::ofstream data(dir / "data.lmp");
  data.precision(17);
  data << "drifting pair\n\n2 atoms\n1 atom types\n\n-0.02 0.02 xlo xhi\n-0.01 0.01 ylo yhi\n-0.01 0.01 zlo zhi\n\n"
       << "Atoms # sphere\n\n1 1 " << 2 * r << " " << density << " -0.00006 0 0\n2 1 " << 2 * r << " " << density
       << " " << -0.00006 + 0.00600615 << " 0 0\n\nVelocities\n\n1 1.25 0 0 0 0 0\n2 0.75 0 0 0 0 0\n";
  std::ofstream in(dir / "in.lmp");
  in << "units si\natom_style sphere\natom_modify map array\nboundary f f f\nnewton off\ncomm_modify vel yes\n"
     << "processors * 1 1\nread_data data.lmp\n"
     << "pair_style fractional horizon 4e-4 log collisions.csv\npair_coeff * * " << pairLaw << "\n"
     << "neighbor 0.0006 bin\nneigh_modify delay 0 every 1 check no\nfix integrate all nve/sphere\ntimestep 2e-6\n"
     << "dump forces all custom 1 forces.txt id x fx\ndump_modify forces sort id format float %.17g\n"
     << extra;
}

// The x force on sphere 1 and its position at every dumped step.
std::vector<std::pair<double, double>> forceOnFirst(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::pair<double, double>> out;
  for (std::string line; std::getline(in, line);) {
    std::istringstream cells(line);
    int id = 0;
    double x = 0, fx = 0;
    if (line.rfind("ITEM", 0) == 0 || !(cells >> id >> x >> fx)) continue;
    if (id == 1) out.emplace_back(x, fx);
  }
  return out;
}

// The drifting pair with `extra` on `ranks` ranks, in a new folder `dir`: the run must succeed.
Outcome runDriftingPair(const fs::path& dir, int ranks, const std::string& extra) {
  fs::create_directories(dir);
  writeDriftingPair(dir, extra);
  const Outcome run = lammps(ranks, {"-in", "in.lmp", "-log", "none"}, dir);
  INFO(run.err);
  REQUIRE(run.exitCode == 0);
  return run;
}

}  // namespace

TEST_CASE("A contact whose atom changes rank mid-collision keeps its memory: the force history is the one-rank one",
          "[lammps]") {
  TempDir tmp;
  std::vector<std::pair<double, double>> histories[2];
  std::vector<std::map<std::string, std::string>> logs[2];
  for (int ranks : {1, 2}) {
    const fs::path dir = tmp.path() / std::to_string(ranks);
    runDriftingPair(dir, ranks, "run 100\n");
    histories[ranks - 1] = forceOnFirst(dir / "forces.txt");
    logs[ranks - 1] = collisions(dir / "collisions.csv");
  }
  REQUIRE(histories[0].size() == 101);
  REQUIRE(histories[1].size() == 101);
  // Sphere 1 crosses x = 0 (the ranks' border) while the force is on.
  std::size_t crossing = 0;
  while (crossing < histories[1].size() && histories[1][crossing].first < 0) ++crossing;
  REQUIRE(crossing > 10);
  REQUIRE(crossing < 40);
  CHECK(histories[1][crossing].second < -0.01);
  CHECK(histories[1][crossing - 1].second < -0.01);
  // The same force at every step, bit for bit, on both sides of the crossing.
  for (std::size_t k = 0; k < histories[0].size(); ++k) {
    INFO("step " << k);
    CHECK(histories[1][k].second == histories[0][k].second);
  }
  REQUIRE(logs[0].size() == 1);
  REQUIRE(logs[1].size() == 1);
  CHECK(logs[1][0] == logs[0][0]);
}

TEST_CASE("A run restarted from write_restart in mid-collision, on 2 ranks, logs the uninterrupted run's collision to the bit",
          "[lammps]") {
  TempDir tmp;
  const fs::path whole = tmp.path() / "whole", parts = tmp.path() / "parts";
  runDriftingPair(whole, 1, "run 100\n");
  // 20 steps: the collision began at step 7; the rest on 2 ranks from the restart file.
  runDriftingPair(parts, 1, "run 20\nwrite_restart mid.restart\n");
  writeContinuation(parts, pairLaw, false, 80);
  const Outcome continued = lammps(2, {"-in", "in.continue", "-log", "none"}, parts);
  INFO(continued.err << continued.out);
  REQUIRE(continued.exitCode == 0);
  const auto expected = collisions(whole / "collisions.csv");
  const auto got = collisions(parts / "continued.csv");
  REQUIRE(expected.size() == 1);
  REQUIRE(got.size() == 1);
  // Every field of the row, to the bit: times (LAMMPS's clock restarts at 0; the style's does not),
  // peaks, outcome.
  CHECK(got[0] == expected[0]);
}

TEST_CASE("Two runs of 50 steps, a collision going on across them, give the log and forces of one run of 100",
          "[lammps]") {
  TempDir tmp;
  const fs::path once = tmp.path() / "once", twice = tmp.path() / "twice";
  runDriftingPair(once, 1, "run 100\n");
  runDriftingPair(twice, 1, "run 50\nrun 50\n");
  // The second run's setup evaluates step 50 again: the contact applies its force, its history is
  // not stepped twice; the first run's unfinished row gives way to the ended one.
  const auto expected = collisions(once / "collisions.csv"), got = collisions(twice / "collisions.csv");
  REQUIRE(expected.size() == 1);
  REQUIRE(got.size() == 1);
  CHECK(got[0] == expected[0]);
  const auto forces = forceOnFirst(twice / "forces.txt"), reference = forceOnFirst(once / "forces.txt");
  REQUIRE(forces.size() == reference.size());  // the dump writes step 50 once
  for (std::size_t k = 0; k < forces.size(); ++k) CHECK(forces[k].second == reference[k].second);
}

namespace {

// The drifting pair met off centre (sphere 2 1 mm aside), sphere 1 spinning, with friction: the
// collision slides, then holds, while sphere 1 crosses x = 0 to the other rank.
void writeFrictionalPair(const fs::path& dir, const std::string& extra) {
  const double r = 0.003, m = 1.413716e-5, density = m / (4.0 / 3.0 * M_PI * r * r * r);
  const double aside = 0.001, along = std::sqrt(0.00600615 * 0.00600615 - aside * aside);
  std::ofstream data(dir / "data.lmp");
  data.precision(17);
  data << "frictional pair\n\n2 atoms\n1 atom types\n\n-0.02 0.02 xlo xhi\n-0.01 0.01 ylo yhi\n-0.01 0.01 zlo zhi\n\n"
       << "Atoms # sphere\n\n1 1 " << 2 * r << " " << density << " -0.00006 0 0\n2 1 " << 2 * r << " " << density << " "
       << -0.00006 + along << " " << aside << " 0\n\nVelocities\n\n1 1.25 0 0 100 0 200\n2 0.75 0 0 0 0 0\n";
  std::ofstream(dir / "in.lmp")
      << "units si\natom_style sphere\natom_modify map array\nboundary f f f\nnewton off\ncomm_modify vel yes\n"
      << "processors * 1 1\nread_data data.lmp\n"
      << "pair_style fractional horizon 4e-4 log collisions.csv\n"
      << "pair_coeff * * " << pairLaw << pairFriction << "\n"
      << "neighbor 0.0006 bin\nneigh_modify delay 0 every 1 check no\nfix integrate all nve/sphere\ntimestep 2e-6\n"
      << "dump loads all custom 1 loads.txt id x fx fy fz tqx tqy tqz\ndump_modify loads sort id format float %.17g\n"
      << extra;
}

// Sphere 1's x and its force and torque at every dumped step: [x, fx, fy, fz, tqx, tqy, tqz].
std::vector<std::array<double, 7>> loadsOnFirst(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::array<double, 7>> out;
  for (std::string line; std::getline(in, line);) {
    std::istringstream cells(line);
    int id = 0;
    std::array<double, 7> row{};
    if (line.rfind("ITEM", 0) == 0 || !(cells >> id)) continue;
    for (double& v : row) cells >> v;
    if (cells && id == 1) out.push_back(row);
  }
  return out;
}

}  // namespace

TEST_CASE("A frictional contact that changes rank mid-collision, runs on in a second run, or is restarted from "
          "write_restart, keeps its friction: the loads and the log of one rank and one run, to the bit",
          "[lammps][friction]") {
  TempDir tmp;
  auto run = [&](const fs::path& dir, int ranks, const std::string& extra) {
    fs::create_directories(dir);
    writeFrictionalPair(dir, extra);
    const Outcome o = lammps(ranks, {"-in", "in.lmp", "-log", "none"}, dir);
    INFO(o.err);
    REQUIRE(o.exitCode == 0);
  };
  run(tmp.path() / "1", 1, "run 100\n");
  run(tmp.path() / "2", 2, "run 100\n");
  const auto one = loadsOnFirst(tmp.path() / "1" / "loads.txt"), two = loadsOnFirst(tmp.path() / "2" / "loads.txt");
  REQUIRE(one.size() == 101);
  REQUIRE(two.size() == 101);
  std::size_t crossing = 0;
  while (crossing < two.size() && two[crossing][0] < 0) ++crossing;
  CAPTURE(crossing);
  REQUIRE(crossing > 10);
  REQUIRE(crossing < 40);
  // Friction acts across the crossing: a force off the line of centres and a torque.
  CHECK(std::abs(two[crossing][2]) > 1e-4);
  CHECK(std::hypot(two[crossing][4], two[crossing][5], two[crossing][6]) > 1e-7);
  for (std::size_t k = 0; k < one.size(); ++k) {
    INFO("step " << k);
    CHECK(two[k] == one[k]);
  }
  const auto log = collisions(tmp.path() / "1" / "collisions.csv");
  REQUIRE(log.size() == 1);
  CHECK(collisions(tmp.path() / "2" / "collisions.csv") == log);

  // Two runs: the second's setup evaluates step 50 again, held contacts included, and applies what
  // the step applied, in the same order (its friction is not stepped twice).
  run(tmp.path() / "twice", 1, "run 50\nrun 50\n");
  CHECK(loadsOnFirst(tmp.path() / "twice" / "loads.txt") == one);
  CHECK(collisions(tmp.path() / "twice" / "collisions.csv") == log);

  // 30 steps (the collision began at step 7, sliding), the rest on 2 ranks from the restart file.
  const fs::path parts = tmp.path() / "parts";
  run(parts, 1, "run 30\nwrite_restart mid.restart\n");
  writeContinuation(parts, pairLaw + pairFriction, true, 70);
  const Outcome continued = lammps(2, {"-in", "in.continue", "-log", "none"}, parts);
  INFO(continued.err << continued.out);
  REQUIRE(continued.exitCode == 0);
  CHECK(collisions(parts / "continued.csv") == log);
  const auto after = loadsOnFirst(parts / "continued.txt");
  REQUIRE(after.size() == 71);
  for (std::size_t k = 0; k < after.size(); ++k) {
    INFO("step " << 30 + k);
    CHECK(after[k] == one[30 + k]);
  }
}

TEST_CASE("Friction switched off or on at a restart: the collision in progress goes on without it, or takes it up "
          "at the next step",
          "[lammps][friction]") {
  TempDir tmp;
  // 30 steps with or without friction (the collision began at step 7), then 20 from the restart
  // file with the other.
  auto restartedWith = [&](const std::string& name, bool frictionFirst) {
    const fs::path dir = tmp.path() / name;
    fs::create_directories(dir);
    writeFrictionalPair(dir, "run 30\nwrite_restart mid.restart\n");
    if (!frictionFirst) {
      std::string input = slurp(dir / "in.lmp");
      input.replace(input.find(pairFriction), pairFriction.size(), "");
      std::ofstream(dir / "in.lmp") << input;
    }
    const Outcome first = lammps(1, {"-in", "in.lmp", "-log", "none"}, dir);
    INFO(first.err);
    REQUIRE(first.exitCode == 0);
    writeContinuation(dir, pairLaw + (frictionFirst ? "" : pairFriction), true, 20);
    const Outcome continued = lammps(1, {"-in", "in.continue", "-log", "none"}, dir);
    INFO(continued.err << continued.out);
    REQUIRE(continued.exitCode == 0);
    const Rows log = collisions(dir / "continued.csv");
    REQUIRE(log.size() == 1);
    CHECK(log[0].at("end_criterion") == "unfinished");  // still going at the end: every step below is in it
    const auto before = loadsOnFirst(dir / "loads.txt"), after = loadsOnFirst(dir / "continued.txt");
    REQUIRE(before.size() == 31);
    REQUIRE(after.size() == 21);
    return std::pair{before, after};
  };
  // Sphere 1's torque: friction's alone (the normal force passes through the centres).
  auto torque = [](const std::array<double, 7>& row) { return std::hypot(row[4], row[5], row[6]); };
  SECTION("off: no torque from the restart's setup on") {
    const auto [before, after] = restartedWith("off", true);
    CHECK(torque(before[30]) > 1e-7);
    for (std::size_t k = 0; k < after.size(); ++k) {
      INFO("step " << 30 + k);
      CHECK(torque(after[k]) == 0);
    }
  }
  SECTION("on: a torque from the step after the restart on") {
    const auto [before, after] = restartedWith("on", false);
    CHECK(torque(before[30]) == 0);
    CHECK(torque(after[0]) == 0);  // the setup applies what step 30 applied
    for (std::size_t k = 1; k < after.size(); ++k) {
      INFO("step " << 30 + k);
      CHECK(torque(after[k]) > 1e-7);
    }
  }
}

TEST_CASE("export-lammps refuses what LAMMPS cannot run yet, naming the scene key, and writes nothing",
          "[lammps]") {
  TempDir tmp;
  const Outcome column = fracviz(
      {"export-lammps", (fs::path(FRACVIZ_SOURCE_DIR) / "scenes/column.json").string(), "-o", "column"}, tmp.path());
  CHECK(column.exitCode == 2);
  CHECK_THAT(column.err, Catch::Contains("study:"));
  CHECK(!fs::exists(tmp.path() / "column"));
  // A folder with something of the user's in it is not written into.
  fs::create_directory(tmp.path() / "mine");
  std::ofstream(tmp.path() / "mine" / "in.lmp") << "the user's\n";
  const Outcome occupied = fracviz({"export-lammps", (fs::path(FRACVIZ_SOURCE_DIR) / "scenes/two_particle.json").string(),
                                    "--variant", "table1_linear2", "-o", "mine"},
                                   tmp.path());
  CHECK(occupied.exitCode == 2);
  CHECK(slurp(tmp.path() / "mine" / "in.lmp") == "the user's\n");
}

TEST_CASE("The contacts' virial is in LAMMPS's pressure, the same on 1 and 2 ranks", "[lammps]") {
  TempDir tmp;
  std::map<long, double> pressure[2];
  for (int ranks : {1, 2}) {
    const Outcome run = runDriftingPair(tmp.path() / std::to_string(ranks), ranks,
                                        "thermo_style custom step press\nthermo_modify format float %.17g\nthermo 10\nrun 100\n");
    std::istringstream lines(run.out);
    for (std::string line; std::getline(lines, line);) {
      std::istringstream cells(line);
      long step = 0;
      double p = 0;
      std::string more;
      if (cells >> step >> p && !(cells >> more)) pressure[ranks - 1][step] = p;
    }
  }
  REQUIRE(pressure[0].count(0) == 1);
  REQUIRE(pressure[0].count(30) == 1);
  // Step 0: the kinetic part alone; step 30, in mid-collision, the contact's virial pushes outwards.
  CHECK(pressure[0][30] > 5 * pressure[0][0]);
  CHECK(pressure[1] == pressure[0]);
}

TEST_CASE("A pair colliding across a periodic boundary, on 1 and 2 ranks, collides as the same pair in the open",
          "[lammps]") {
  // The two-particle scene's pair (fractional law), once in a box open along x and once wrapped
  // around a periodic x boundary at +-10 mm. On one rank the pair meets through an image of each
  // sphere, on two across the ranks' border.
  TempDir tmp;
  const double r = 0.003, m = 1.413716e-5, density = m / (4.0 / 3.0 * M_PI * r * r * r);
  auto write = [&](const fs::path& dir, bool periodic) {
    fs::create_directories(dir);
    std::ofstream data(dir / "data.lmp");
    data.precision(17);
    const double x1 = periodic ? 0.007 : -0.003, x2 = periodic ? -0.01 + (0.00600615 - 0.003) : -0.003 + 0.00600615;
    data << "pair\n\n2 atoms\n1 atom types\n\n-0.01 0.01 xlo xhi\n-0.01 0.01 ylo yhi\n-0.01 0.01 zlo zhi\n\n"
         << "Atoms # sphere\n\n1 1 " << 2 * r << " " << density << " " << x1 << " 0 0\n2 1 " << 2 * r << " " << density
         << " " << x2 << " 0 0\n\nVelocities\n\n1 0.25 0 0 0 0 0\n2 -0.25 0 0 0 0 0\n";
    std::ofstream(dir / "in.lmp") << "units si\natom_style sphere\natom_modify map array\nboundary " << (periodic ? "p" : "f")
                                  << " f f\nnewton off\ncomm_modify vel yes\nprocessors * 1 1\nread_data data.lmp\n"
                                  << "pair_style fractional horizon 1.2e-3 log collisions.csv\n"
                                  << "pair_coeff * * " << pairLaw << "\nneighbor 0.0006 bin\n"
                                  << "fix integrate all nve/sphere\ntimestep 2e-6\nrun 200\n";
  };
  write(tmp.path() / "open", false);
  REQUIRE(lammps(1, {"-in", "in.lmp", "-log", "none"}, tmp.path() / "open").exitCode == 0);
  const auto expected = collisions(tmp.path() / "open" / "collisions.csv");
  REQUIRE(expected.size() == 1);
  for (int ranks : {1, 2}) {
    INFO("ranks " << ranks);
    const fs::path dir = tmp.path() / ("periodic" + std::to_string(ranks));
    write(dir, true);
    const Outcome run = lammps(ranks, {"-in", "in.lmp", "-log", "none"}, dir);
    INFO(run.err << run.out);
    REQUIRE(run.exitCode == 0);
    const auto got = collisions(dir / "collisions.csv");
    REQUIRE(got.size() == 1);
    CHECK(got[0].at("end_criterion") == expected[0].at("end_criterion"));
    // The positions differ by the box length, so the distances round differently: 1e-9, not bits.
    for (const char* key : {"t_begin", "collisional_time", "peak_force", "restitution"})
      CHECK(relative(number(got[0], key), number(expected[0], key)) <= 1e-9);
  }
}

TEST_CASE("An overlap past a radius is a warning, or with beyond error the run's end, naming the pair", "[lammps]") {
  // k = 0.1 N/m: the head-on pair at 0.5 m/s closes to about 4.2 mm, past the 3 mm radii, after
  // about 6.7 ms (3,350 steps).
  TempDir tmp;
  for (const std::string mode : {"warn", "error"}) {
    INFO(mode);
    const fs::path dir = tmp.path() / mode;
    fs::create_directory(dir);
    writeDriftingPair(dir, "run 4000\n");
    std::string script = slurp(dir / "in.lmp");
    script.replace(script.find("log collisions.csv"), 18, "beyond " + mode + " log collisions.csv");
    script.replace(script.find(pairLaw), pairLaw.size(), "linear k 0.1 c 0");
    std::ofstream(dir / "in.lmp") << script;
    const Outcome run = lammps(1, {"-in", "in.lmp", "-log", "none"}, dir);
    CHECK_THAT(run.out + run.err, Catch::Contains("spheres 1 and 2 overlap by") && Catch::Contains("past the radius of sphere"));
    CHECK((run.exitCode == 0) == (mode == "warn"));
  }
}

TEST_CASE("pair_style fractional refuses newton on and an existing collision log, by name", "[lammps]") {
  TempDir tmp;
  writeDriftingPair(tmp.path(), "run 10\n");
  {
    std::string script = slurp(tmp.path() / "in.lmp");
    script.replace(script.find("newton off"), 10, "newton on");
    std::ofstream(tmp.path() / "in.lmp") << script;
  }
  const Outcome newton = lammps(1, {"-in", "in.lmp", "-log", "none"}, tmp.path());
  CHECK(newton.exitCode != 0);
  CHECK_THAT(newton.out + newton.err, Catch::Contains("newton off"));
  writeDriftingPair(tmp.path(), "run 10\n");
  std::ofstream(tmp.path() / "collisions.csv") << "the user's\n";
  const Outcome existing = lammps(1, {"-in", "in.lmp", "-log", "none"}, tmp.path());
  CHECK(existing.exitCode != 0);
  CHECK_THAT(existing.out + existing.err, Catch::Contains("collisions.csv: the file exists"));
  CHECK(slurp(tmp.path() / "collisions.csv") == "the user's\n");
}

TEST_CASE("pair_style fractional's friction refuses a bad value and a fix that adds forces after its held contacts, by name",
          "[lammps][friction]") {
  TempDir tmp;
  auto runWith = [&](const std::string& from, const std::string& to, const std::string& extra) {
    const fs::path dir = tmp.path() / std::to_string(std::hash<std::string>{}(to + extra));
    fs::create_directories(dir);
    writeFrictionalPair(dir, extra);
    std::string script = slurp(dir / "in.lmp");
    if (!from.empty()) script.replace(script.find(from), from.size(), to);
    std::ofstream(dir / "in.lmp") << script;
    const Outcome o = lammps(1, {"-in", "in.lmp", "-log", "none"}, dir);
    return o.exitCode != 0 ? o.out + o.err : std::string("exit 0");
  };
  CHECK_THAT(runWith("dynamicCoefficient 0.4", "dynamicCoefficient 0.6", "run 10\n"),
             Catch::Contains("pair_coeff fractional friction.dynamicCoefficient: must be <= staticCoefficient (0.5)"));
  CHECK_THAT(runWith("dynamicCoefficient 0.4", "dynamicCoefficient 0.4 grip 2", "run 10\n"),
             Catch::Contains("friction.grip: unknown key"));
  CHECK_THAT(runWith("dynamicCoefficient 0.4", "dynamicCoefficient 0.4 direction sideways", "run 10\n"),
             Catch::Contains("friction.direction"));
  // Gravity defined after the first run would add its force after the held contacts are solved.
  CHECK_THAT(runWith("", "", "run 10\nfix down all gravity 9.81 vector 0 0 -1\nrun 10\n"),
             Catch::Contains("fix down (gravity) adds its forces after"));
  CHECK(runWith("", "", "fix down all gravity 9.81 vector 0 0 -1\nrun 10\nrun 10\n") == "exit 0");
}

TEST_CASE("8000 spheres of a fractional gas on 1 and 2 ranks: the same collisions and kinetic energy after 500 steps",
          "[lammps]") {
  // A 20^3 lattice of 3 mm spheres, 6.6 mm apart, with velocities of up to 0.5 m/s per axis from a
  // fixed sequence: about a tenth of them collide in 500 steps of 2 us. The two runs differ only
  // in the order each atom's pair forces are summed, a rounding of 1e-16 relative per step.
  TempDir tmp;
  const int side = 20;
  const double r = 0.003, m = 1.413716e-5, spacing = 0.0066, density = m / (4.0 / 3.0 * M_PI * r * r * r);
  std::ofstream data(tmp.path() / "data.lmp");
  data.precision(17);
  data << "gas\n\n" << side * side * side << " atoms\n1 atom types\n\n";
  for (const char* axis : {"x", "y", "z"}) data << -spacing << " " << side * spacing << " " << axis << "lo " << axis << "hi\n";
  data << "\nAtoms # sphere\n\n";
  std::uint64_t state = 12345;
  auto uniform = [&] {  // in [-0.5, 0.5): a 64-bit LCG's top bits
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5;
  };
  std::ostringstream velocities;
  int id = 0;
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j)
      for (int k = 0; k < side; ++k) {
        ++id;
        data << id << " 1 " << 2 * r << " " << density << " " << i * spacing << " " << j * spacing << " " << k * spacing << "\n";
        velocities << id << " " << uniform() << " " << uniform() << " " << uniform() << " 0 0 0\n";
      }
  data << "\nVelocities\n\n" << velocities.str();
  data.close();
  std::ofstream(tmp.path() / "in.lmp")
      << "units si\natom_style sphere\natom_modify map array\nboundary m m m\nnewton off\ncomm_modify vel yes\n"
      << "read_data data.lmp\npair_style fractional horizon 1e-3 log collisions.csv\n"
      << "pair_coeff * * " << pairLaw << "\nneighbor 0.0006 bin\nneigh_modify delay 0 every 1 check yes\n"
      << "fix integrate all nve/sphere\ntimestep 2e-6\ncompute energy all ke\nthermo_style custom step c_energy\n"
      << "thermo_modify format float %.17g\nthermo 500\nrun 500\n";
  double energy[2] = {0, 0};
  std::size_t ended[2] = {0, 0};
  for (int ranks : {1, 2}) {
    const fs::path dir = tmp.path() / std::to_string(ranks);
    fs::create_directory(dir);
    fs::copy_file(tmp.path() / "data.lmp", dir / "data.lmp");
    fs::copy_file(tmp.path() / "in.lmp", dir / "in.lmp");
    const Outcome run = lammps(ranks, {"-in", "in.lmp", "-log", "none"}, dir);
    INFO(run.err << run.out.substr(run.out.size() > 2000 ? run.out.size() - 2000 : 0));
    REQUIRE(run.exitCode == 0);
    std::istringstream lines(run.out);
    for (std::string line; std::getline(lines, line);) {
      std::istringstream cells(line);
      long step = 0;
      double e = 0;
      if (cells >> step >> e && step == 500) energy[ranks - 1] = e;
    }
    for (const auto& row : collisions(dir / "collisions.csv"))
      if (row.at("end_criterion") != "unfinished") ++ended[ranks - 1];
  }
  INFO("collisions ended: " << ended[0] << " and " << ended[1] << "; kinetic energy " << energy[0] << " and " << energy[1]);
  REQUIRE(ended[0] > 100);
  CHECK(ended[1] == ended[0]);
  CHECK(energy[0] > 0);
  CHECK(relative(energy[1], energy[0]) <= 1e-9);
}

TEST_CASE("The 8000-sphere dense packing exported: the packing engine's collisions on 1 and 2 ranks, the same energy",
          "[lammps]") {
  // bench/dense_scene.cpp's packing (20^3 spheres settling on 6 walls under gravity, fractional law
  // with the fast memory), without friction and with it, 500 steps of 1 us. The packing engine and
  // the two rank counts differ only in the order each sphere's forces are summed (1e-16 relative
  // per step). The held contacts are solved in no order, so that order is not amplified: over 500
  // steps the same collisions end and the kinetic energy agrees within 1e-9 (measured with
  // friction: 3.6e-13).
  const bool friction = GENERATE(false, true);
  CAPTURE(friction);
  TempDir tmp;
  const std::string command = quoted(FRACVIZ_DENSE_SCENE_EXE) + " --out " + quoted((tmp.path() / "dense").string()) +
                              " --n 20 --law fractional --memory fast --steps 500 --engine packing --friction " +
                              (friction ? "on" : "off") + " >/dev/null";
  REQUIRE(std::system(command.c_str()) == 0);
  const fs::path packing = tmp.path() / "packing";
  REQUIRE(fracviz({(tmp.path() / "dense.json").string(), "-o", packing.string(), "--quiet", "--threads", "1"}, tmp.path())
              .exitCode == 0);
  std::size_t expected = 0;
  for (const auto& row : collisions(packing / "base" / "collisions.csv"))
    if (row.at("end_criterion") != "unfinished") ++expected;
  REQUIRE(expected > 1000);
  double energy[2] = {0, 0};
  for (int ranks : {1, 2}) {
    INFO("ranks " << ranks);
    const fs::path dir = tmp.path() / std::to_string(ranks);
    REQUIRE(fracviz({"export-lammps", (tmp.path() / "dense.json").string(), "-o", dir.string()}, tmp.path()).exitCode == 0);
    std::string script = slurp(dir / "in.lmp");
    script.replace(script.find("\nrun "), 1, "\nthermo_modify format float %.17g\n");
    std::ofstream(dir / "in.lmp") << script;
    const Outcome run = lammps(ranks, {"-in", "in.lmp", "-log", "none"}, dir);
    INFO(run.err);
    REQUIRE(run.exitCode == 0);
    std::istringstream lines(run.out);
    for (std::string line; std::getline(lines, line);) {
      std::istringstream cells(line);
      long step = 0;
      double time = 0, e = 0;
      int atoms = 0;
      if (cells >> step >> time >> atoms >> e && step == 500) energy[ranks - 1] = e;
    }
    std::size_t ended = 0;
    for (const auto& row : collisions(dir / "collisions.csv"))
      if (row.at("end_criterion") != "unfinished") ++ended;
    CHECK(ended == expected);
  }
  CHECK(energy[0] > 0);
  CHECK(relative(energy[1], energy[0]) <= 1e-9);
}
