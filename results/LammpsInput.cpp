#include "results/LammpsInput.hpp"

#include "engine/core/NumberText.hpp"
#include "engine/laws/LawRegistry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace fracviz {

namespace {

// The law's registered parameters that the scene gives (the resolved scene, checked by the loader).
std::string lawArguments(const nlohmann::json& law, const std::string& where) {
  const nlohmann::json& given = law.at("type");
  const std::string type = given.is_string() ? given.get<std::string>() : "";
  const LawSpec* spec = findLaw(type);
  if (!spec) throw LammpsExportRefused(where + ".type: \"" + type + "\" is not a registered law");
  std::string out = type;
  for (const LawParameter& p : spec->parameters) {
    if (!law.contains(p.name)) continue;
    const nlohmann::json& value = law.at(p.name);
    if (value.is_null()) continue;
    out += " " + p.name + " ";
    switch (p.kind) {
      case LawParameter::Kind::Number: out += value.is_number() ? formatNumber(value.get<double>()) : "?"; break;
      case LawParameter::Kind::Flag: out += value.is_boolean() && value.get<bool>() ? "yes" : "no"; break;
      case LawParameter::Kind::Choice: out += value.is_string() ? value.get<std::string>() : "?"; break;
    }
  }
  return out;
}

// The scene's friction object (the resolved scene's, checked by the loader) as `friction name value
// ...`, the same names; "" without one.
std::string frictionArguments(const nlohmann::json* friction) {
  if (!friction || !friction->is_object()) return "";
  std::string out = " friction";
  for (const auto& [name, value] : friction->items()) {
    if (value.is_null()) continue;
    out += " " + name + " " + (value.is_number() ? formatNumber(value.get<double>()) : value.get<std::string>());
  }
  return out;
}

// "x y z", each number read back bit for bit.
std::string vectorText(const Vec3& v) {
  return formatNumber(v[0]) + " " + formatNumber(v[1]) + " " + formatNumber(v[2]);
}

// How LAMMPS's atom_style sphere computes a mass from the data file's diameter and density.
double lammpsMass(double radius, double density) { return 4.0 * std::numbers::pi / 3.0 * radius * radius * radius * density; }

}  // namespace

LammpsInput lammpsInputFor(const RunSpec& run, const std::string& scene) {
  if (run.spheres.empty()) throw LammpsExportRefused("particles: a LAMMPS run needs at least one sphere");
  for (const Sphere& s : run.spheres)
    if (s.id <= 0)
      throw LammpsExportRefused("particles: sphere id " + std::to_string(s.id) + " is not a LAMMPS atom ID (ids must be > 0)");
  const nlohmann::json& laws = run.resolved.at("laws");
  const nlohmann::json& sphereLaw = laws.at("spheres");
  const nlohmann::json* friction = run.resolved.contains("friction") ? &run.resolved.at("friction") : nullptr;
  const nlohmann::json* sphereFriction = friction && friction->contains("spheres") ? &friction->at("spheres") : nullptr;
  const nlohmann::json* wallFriction = friction && friction->contains("walls") ? &friction->at("walls") : sphereFriction;

  const double dt = run.settings.timeStep;
  const auto steps = static_cast<long long>(std::ceil(run.duration / dt - 1e-9));
  const long long every =
      run.everyTime > 0 ? std::max(1LL, std::llround(run.everyTime / dt)) : std::max(1LL, static_cast<long long>(run.every));
  double smallest = std::numeric_limits<double>::infinity();
  for (const Sphere& s : run.spheres) smallest = std::min(smallest, s.radius);
  const double skin = run.skin > 0 ? run.skin : 0.2 * smallest;  // the packing engine's default: a tenth of the diameter

  std::ostringstream data;
  data << "fracviz export-lammps: scene " << scene << ", variant " << run.name << "\n\n"
       << run.spheres.size() << " atoms\n1 atom types\n\n";
  Eigen::Vector3d low = run.initial.position.rowwise().minCoeff(), high = run.initial.position.rowwise().maxCoeff();
  const double margin = 2 * std::max_element(run.spheres.begin(), run.spheres.end(), [](const Sphere& a, const Sphere& b) {
                              return a.radius < b.radius;
                            })->radius;
  const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k)
    data << formatNumber(low[k] - margin) << " " << formatNumber(high[k] + margin) << " " << axis[k] << "lo " << axis[k]
         << "hi\n";
  std::ostringstream masses;  // where LAMMPS's own mass from the density is not the scene's to the bit
  data << "\nAtoms # sphere\n\n";
  for (std::size_t k = 0; k < run.spheres.size(); ++k) {
    const Sphere& s = run.spheres[k];
    const double density = s.mass / (4.0 * std::numbers::pi / 3.0 * s.radius * s.radius * s.radius);
    const auto c = static_cast<Eigen::Index>(k);
    data << s.id << " 1 " << formatNumber(2 * s.radius) << " " << formatNumber(density) << " "
         << vectorText(run.initial.position.col(c)) << "\n";
    if (lammpsMass(s.radius, density) != s.mass) masses << "set atom " << s.id << " mass " << formatNumber(s.mass) << "\n";
  }
  data << "\nVelocities\n\n";
  for (std::size_t k = 0; k < run.spheres.size(); ++k) {
    const auto c = static_cast<Eigen::Index>(k);
    data << run.spheres[k].id << " " << vectorText(run.initial.velocity.col(c)) << " "
         << vectorText(run.initial.omega.col(c)) << "\n";
  }

  std::ostringstream in;
  in << "# fracviz export-lammps: scene " << scene << ", variant " << run.name << "\n"
     << "# Run: mpirun -np 2 fracviz-lammps -in in.lmp   (docs/lammps.md)\n"
     << "units si\ndimension 3\natom_style sphere\natom_modify map array\n"
     << "boundary m m m\n"
     << "# pair_style fractional computes a pair across two ranks on both: newton off, ghost velocities\n"
     << "newton off\ncomm_modify vel yes\n"
     << "read_data data.lmp\n"
     << masses.str()
     << "pair_style fractional horizon " << formatNumber(run.duration) << " decay " << formatNumber(run.settings.decayThreshold)
     << " touch " << formatNumber(run.settings.touchTolerance) << (run.overlapBeyondRadiusFails ? " beyond error" : "")
     << " log collisions.csv\n"
     << "pair_coeff * * " << lawArguments(sphereLaw, "laws.spheres") << frictionArguments(sphereFriction) << "\n";
  if (!run.walls.empty()) {  // on the sphere-wall law: laws.walls, else the spheres' law
    in << "fix walls all fracviz/walls";
    for (const Wall& w : run.walls) in << " wall " << w.id << " " << vectorText(w.point) << " " << vectorText(w.normal);
    in << " law "
       << (laws.contains("walls") ? lawArguments(laws.at("walls"), "laws.walls") : lawArguments(sphereLaw, "laws.spheres"))
       << frictionArguments(wallFriction) << "\n";
  }
  in << "neighbor " << formatNumber(skin) << " bin\nneigh_modify delay 0 every 1 check yes\n"
     << "fix integrate all nve/sphere\n";
  const Vec3& g = run.settings.gravity;
  if (g.norm() > 0)
    in << "fix gravity all gravity " << formatNumber(g.norm()) << " vector " << vectorText(g) << "\n";
  in << "timestep " << formatNumber(dt) << "\n"
     << "thermo_style custom step time atoms ke\nthermo " << std::max(1LL, steps / 20) << "\n"
     << "dump frames all custom " << every
     << " frames.lammpstrj id type radius mass x y z vx vy vz omegax omegay omegaz fx fy fz\n"
     << "dump_modify frames sort id time yes\n"
     << "run " << steps << "\n";
  return LammpsInput{in.str(), data.str()};
}

}  // namespace fracviz
