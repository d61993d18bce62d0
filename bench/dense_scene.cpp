// Dense-packing benchmark scene: writes the same physics for fracviz and for LAMMPS.
//
// n x n x n spheres (d = 3 mm, 2500 kg/m^3) on a simple-cubic lattice of spacing s = (1 + gap) d in a
// closed box of six plane walls, each wall s/2 from the outermost centres (a gap of (s - d)/2), under
// gravity -9.81 z. Every sphere gets a small random velocity (uniform per component in
// [-jitter, jitter], a fixed seed), so lateral gaps close too and the events are not synchronised
// by the lattice's symmetry. Output, for --out PREFIX:
//   PREFIX.json           fracviz scene (outputs minimal: a frame at the start and at the end;
//                         with --frames F, VTK frames and run.h5 every S/F steps)
//   PREFIX.data           LAMMPS data file (atom_style sphere) with the same positions and velocities
//   PREFIX.hooke.lmp      LAMMPS input: pair_style gran/hooke/history + fix wall/gran hooke/history
//   PREFIX.granular.lmp   LAMMPS input: pair_style granular (hooke, damping velocity) + fix wall/gran granular
//   PREFIX.params         key=value lines: the numbers derived here, for bench/dense.sh's report
// The LAMMPS files are written for the linear law only (LAMMPS has no fractional law).
// Standard library only. Usage: fracviz_dense_scene --help
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace {

constexpr double pi = std::numbers::pi;

struct Options {
  int n = 20;
  std::string law = "linear";  // linear | fractional
  bool friction = false;
  long steps = 1000;
  double dt = 1e-6;           // s
  double diameter = 3e-3;     // m
  double density = 2500;      // kg/m^3
  double gap = 1e-5;          // (spacing - d) / d: 30 nm, below the overlaps (0.1-0.2 um), so contacts form in a few steps
  double k = 1e5;             // N/m, sphere-sphere and sphere-wall
  double c = 0.4;             // N s/m (linear law)
  std::optional<double> fractionalC;  // N s/m; default sqrt(k m_eff): the linear law's time scale
  double a = 0.3197;          // fractional order
  std::string memory;         // fractional "memory" key ("exact" | "fast"); empty: not written (the loader's default: fast where it applies)
  double mu = 0.5;            // friction coefficient when --friction on
  double jitter = 5e-3;       // m/s
  std::uint64_t seed = 7;
  double skin = 0.1;          // LAMMPS neighbour skin as a fraction of d
  std::string out;            // output prefix
  std::string name;           // fracviz scene name; default from the parameters
  std::string engine;         // fracviz "engine.type" ("event" | "packing"); empty: not written (the event engine)
  long frames = 0;            // --frames: VTK frames and run.h5 at this many evenly spaced steps; 0: a frame at the start and the end, no VTK, no run.h5
};

[[noreturn]] void usage(int code) {
  (code == 0 ? std::cout : std::cerr) <<
      "Usage: fracviz_dense_scene --out PREFIX [--n N] [--law linear|fractional] [--friction on|off]\n"
      "         [--steps S] [--dt DT] [--k K] [--c C] [--fractional-c C] [--a A] [--memory exact|fast]\n"
      "         [--mu MU] [--gap G] [--jitter V] [--seed S] [--skin F] [--name NAME] [--engine event|packing]\n"
      "         [--frames F]\n"
      "Writes PREFIX.json (fracviz), PREFIX.data, PREFIX.hooke.lmp, PREFIX.granular.lmp (LAMMPS, linear\n"
      "law only) and PREFIX.params for n^3 spheres (d = 3 mm, 2500 kg/m^3) on a cubic lattice of spacing\n"
      "(1 + G) d in a box of 6 walls under gravity. Defaults: n 20, linear, friction off, 1000 steps of\n"
      "1e-6 s, k 1e5 N/m, c 0.4 N s/m, fractional c sqrt(k m/2), a 0.3197, mu 0.5, G 1e-5, V 5e-3 m/s,\n"
      "seed 7, skin 0.1 d. --engine packing makes `fracviz PREFIX.json` run the packing engine (the\n"
      "scene's \"engine\"; fracviz_packing_run always does); without it the scene names no engine.\n"
      "--frames F: the scene writes VTK frames and run.h5 every S/F steps (default: only collisions.csv\n"
      "and a frame at the start and the end, for the benchmarks).\n";
  std::exit(code);
}

double parseDouble(std::string_view key, const std::string& text) {
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
    throw std::runtime_error(std::string(key) + ": not a number: " + text);
  return value;
}

long parseLong(std::string_view key, const std::string& text) {
  long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size())
    throw std::runtime_error(std::string(key) + ": not an integer: " + text);
  return value;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view key = argv[i];
    if (key == "-h" || key == "--help") usage(0);
    if (i + 1 >= argc) throw std::runtime_error(std::string(key) + ": missing value");
    const std::string value = argv[++i];
    if (key == "--n") o.n = static_cast<int>(parseLong(key, value));
    else if (key == "--law") o.law = value;
    else if (key == "--friction") {
      if (value != "on" && value != "off") throw std::runtime_error("--friction: on or off, got " + value);
      o.friction = value == "on";
    }
    else if (key == "--steps") o.steps = parseLong(key, value);
    else if (key == "--dt") o.dt = parseDouble(key, value);
    else if (key == "--k") o.k = parseDouble(key, value);
    else if (key == "--c") o.c = parseDouble(key, value);
    else if (key == "--fractional-c") o.fractionalC = parseDouble(key, value);
    else if (key == "--a") o.a = parseDouble(key, value);
    else if (key == "--memory") o.memory = value;
    else if (key == "--mu") o.mu = parseDouble(key, value);
    else if (key == "--gap") o.gap = parseDouble(key, value);
    else if (key == "--jitter") o.jitter = parseDouble(key, value);
    else if (key == "--seed") o.seed = static_cast<std::uint64_t>(parseLong(key, value));
    else if (key == "--skin") o.skin = parseDouble(key, value);
    else if (key == "--out") o.out = value;
    else if (key == "--name") o.name = value;
    else if (key == "--engine") o.engine = value;
    else if (key == "--frames") o.frames = parseLong(key, value);
    else throw std::runtime_error("unknown option " + std::string(key));
  }
  if (o.out.empty()) throw std::runtime_error("--out PREFIX is required");
  if (o.n < 1 || o.n > 1000) throw std::runtime_error("--n: must be in [1, 1000]");
  if (o.law != "linear" && o.law != "fractional") throw std::runtime_error("--law: linear or fractional, got " + o.law);
  if (!o.memory.empty() && o.memory != "exact" && o.memory != "fast")
    throw std::runtime_error("--memory: exact or fast, got " + o.memory);
  if (!o.memory.empty() && o.law != "fractional") throw std::runtime_error("--memory: only for the fractional law");
  if (!o.engine.empty() && o.engine != "event" && o.engine != "packing")
    throw std::runtime_error("--engine: event or packing, got " + o.engine);
  if (o.steps < 1) throw std::runtime_error("--steps: must be >= 1");
  if (o.frames < 0 || o.frames > o.steps) throw std::runtime_error("--frames: must be in [0, --steps]");
  if (!(o.dt > 0) || !(o.k > 0) || !(o.c >= 0) || !(o.gap > 0) || !(o.jitter >= 0) || !(o.skin > 0))
    throw std::runtime_error("--dt, --k, --gap, --skin must be > 0, --c and --jitter >= 0");
  if (o.fractionalC && !(*o.fractionalC > 0)) throw std::runtime_error("--fractional-c: must be > 0");
  if (!(o.a > 0 && o.a < 1)) throw std::runtime_error("--a: must be in (0, 1)");
  if (!(o.mu > 0 && o.mu <= 10)) throw std::runtime_error("--mu: must be in (0, 10]");
  if (o.name.empty())
    o.name = "dense_n" + std::to_string(o.n) + "_" + o.law + (o.friction ? "_friction" : "_frictionless");
  return o;
}

// Shortest text that reads back as the same double (JSON and LAMMPS both parse it with strtod rules).
std::string num(double value) {
  std::array<char, 32> text{};
  const auto result = std::to_chars(text.data(), text.data() + text.size(), value);
  return std::string(text.data(), result.ptr);
}

// Six significant digits, for numbers that are settings rather than data (the neighbour skin).
std::string short6(double value) {
  std::array<char, 32> text{};
  std::snprintf(text.data(), text.size(), "%.6g", value);
  return text.data();
}

struct Sphere {
  std::array<double, 3> x, v;
};

// The lattice and the jitter. mt19937_64's sequence is fixed by the standard; the mapping to
// [-1, 1) is done here (std::uniform_real_distribution is implementation-defined).
std::vector<Sphere> lattice(const Options& o, double spacing) {
  std::mt19937_64 random(o.seed);
  auto uniform = [&] { return static_cast<double>(random() >> 11) * 0x1p-52 - 1.0; };
  std::vector<Sphere> spheres;
  spheres.reserve(static_cast<std::size_t>(o.n) * o.n * o.n);
  for (int iz = 0; iz < o.n; ++iz)
    for (int iy = 0; iy < o.n; ++iy)
      for (int ix = 0; ix < o.n; ++ix) {
        Sphere s{{(ix + 0.5) * spacing, (iy + 0.5) * spacing, (iz + 0.5) * spacing}, {}};
        for (double& component : s.v) component = o.jitter * uniform();
        spheres.push_back(s);
      }
  return spheres;
}

std::ofstream open(const std::string& path) {
  std::ofstream file(path);
  if (!file) throw std::runtime_error("cannot write " + path);
  return file;
}

void finish(std::ofstream& file, const std::string& path) {  // a full disk shows here, not as a short file
  file.close();
  if (!file) throw std::runtime_error("error writing " + path);
}

struct Derived {
  double radius, spacing, side, mass, pairMass, fractionalC;
  double omegaPair, zetaPair, tcPair, ePair;      // linear law, sphere-sphere (m_eff = m/2)
  double omegaWall, zetaWall, tcWall;             // linear law, sphere-wall (m_eff = m)
  double gammaPair, gammaWall;                    // LAMMPS gran/hooke gamma_n = c / m_eff
  double kt;                                      // LAMMPS tangential stiffness, 2/7 kn
};

Derived derive(const Options& o) {
  Derived d{};
  d.radius = o.diameter / 2;
  d.spacing = (1 + o.gap) * o.diameter;
  d.side = o.n * d.spacing;
  d.mass = 4.0 / 3.0 * pi * d.radius * d.radius * d.radius * o.density;
  d.pairMass = d.mass / 2;
  d.fractionalC = o.fractionalC.value_or(std::sqrt(o.k * d.pairMass));
  // Damped oscillator m x'' + c x' + k x = 0: omega_d = omega_0 sqrt(1 - zeta^2), half period pi / omega_d.
  // The clipped law (R >= 0) ends slightly earlier, at zero force; both are close to this t_c.
  auto halfPeriod = [&](double m, double& omega, double& zeta) {
    omega = std::sqrt(o.k / m);
    zeta = o.c / (2 * std::sqrt(o.k * m));
    return zeta < 1 ? pi / (omega * std::sqrt(1 - zeta * zeta)) : std::nan("");
  };
  d.tcPair = halfPeriod(d.pairMass, d.omegaPair, d.zetaPair);
  d.tcWall = halfPeriod(d.mass, d.omegaWall, d.zetaWall);
  d.ePair = std::exp(-d.zetaPair * pi / std::sqrt(1 - d.zetaPair * d.zetaPair));
  d.gammaPair = o.c / d.pairMass;
  d.gammaWall = o.c / d.mass;
  d.kt = 2.0 / 7.0 * o.k;
  return d;
}

void writeFracviz(const Options& o, const Derived& d, const std::vector<Sphere>& spheres) {
  std::ofstream f = open(o.out + ".json");
  f << "{\n  \"name\": \"" << o.name << "\",\n";
  f << "  \"description\": \"dense benchmark: " << spheres.size() << " spheres d = " << num(o.diameter)
    << " m, " << num(o.density) << " kg/m^3 on a cubic lattice (spacing " << num(1 + o.gap)
    << " d) in a box of 6 walls under gravity, " << o.law << " law, friction " << (o.friction ? "on" : "off")
    << ", " << o.steps << " steps of " << num(o.dt) << " s; written by fracviz_dense_scene\",\n";
  // steps * dt: the run loop stops within locateTolerance * dt of the duration, so this is `steps` grid steps.
  f << "  \"time\": {\"step\": " << num(o.dt) << ", \"duration\": " << num(static_cast<double>(o.steps) * o.dt) << "},\n";
  f << "  \"gravity\": [0, 0, -9.81],\n";
  if (!o.engine.empty()) f << "  \"engine\": {\"type\": \"" << o.engine << "\"},\n";
  if (o.law == "linear") {
    f << "  \"laws\": {\"spheres\": {\"type\": \"linear\", \"k\": " << num(o.k) << ", \"c\": " << num(o.c) << "}},\n";
  } else {
    f << "  \"laws\": {\"spheres\": {\"type\": \"fractional\", \"k\": " << num(o.k) << ", \"c\": " << num(d.fractionalC)
      << ", \"a\": " << num(o.a);
    if (!o.memory.empty()) f << ", \"memory\": \"" << o.memory << "\"";
    f << "}},\n";
  }
  if (o.friction)  // rolling resistance off: LAMMPS' gran/hooke/history has none
    f << "  \"friction\": {\"spheres\": {\"staticCoefficient\": " << num(o.mu) << ", \"rollingLever\": 0}},\n";
  f << "  \"particles\": [\n";
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    const Sphere& s = spheres[i];
    f << "    {\"radius\": " << num(d.radius) << ", \"density\": " << num(o.density) << ", \"position\": [" << num(s.x[0])
      << ", " << num(s.x[1]) << ", " << num(s.x[2]) << "], \"velocity\": [" << num(s.v[0]) << ", " << num(s.v[1])
      << ", " << num(s.v[2]) << "]}" << (i + 1 < spheres.size() ? ",\n" : "\n");
  }
  f << "  ],\n";
  const std::string L = num(d.side);
  f << "  \"walls\": [\n"
    << "    {\"point\": [0, 0, 0], \"normal\": [1, 0, 0]},\n"
    << "    {\"point\": [" << L << ", 0, 0], \"normal\": [-1, 0, 0]},\n"
    << "    {\"point\": [0, 0, 0], \"normal\": [0, 1, 0]},\n"
    << "    {\"point\": [0, " << L << ", 0], \"normal\": [0, -1, 0]},\n"
    << "    {\"point\": [0, 0, 0], \"normal\": [0, 0, 1]},\n"
    << "    {\"point\": [0, 0, " << L << "], \"normal\": [0, 0, -1]}\n  ],\n";
  // Without --frames: frames at t = 0 and at the end only; collisions.csv is still written (the
  // contacts at the end).
  if (o.frames > 0)
    f << "  \"output\": {\"every\": " << o.steps / o.frames << ", \"events\": false, \"summaryCollisions\": false}\n}\n";
  else
    f << "  \"output\": {\"every\": " << o.steps << ", \"events\": false, \"vtk\": false, \"hdf5\": false, \"summaryCollisions\": false}\n}\n";
  finish(f, o.out + ".json");
}

void writeLammpsData(const Options& o, const Derived& d, const std::vector<Sphere>& spheres) {
  std::ofstream f = open(o.out + ".data");
  const std::string L = num(d.side);
  f << "LAMMPS data file: " << o.name << " (fracviz_dense_scene; the same spheres as " << o.name << ".json)\n\n"
    << spheres.size() << " atoms\n1 atom types\n\n"
    << "0 " << L << " xlo xhi\n0 " << L << " ylo yhi\n0 " << L << " zlo zhi\n\n"
    << "Atoms # sphere\n\n";  // atom-ID atom-type diameter density x y z
  for (std::size_t i = 0; i < spheres.size(); ++i)
    f << i + 1 << " 1 " << num(o.diameter) << ' ' << num(o.density) << ' ' << num(spheres[i].x[0]) << ' '
      << num(spheres[i].x[1]) << ' ' << num(spheres[i].x[2]) << '\n';
  f << "\nVelocities\n\n";  // atom-ID vx vy vz wx wy wz
  for (std::size_t i = 0; i < spheres.size(); ++i)
    f << i + 1 << ' ' << num(spheres[i].v[0]) << ' ' << num(spheres[i].v[1]) << ' ' << num(spheres[i].v[2])
      << " 0 0 0\n";
  finish(f, o.out + ".data");
}

// style "hooke": pair gran/hooke/history; style "granular": pair granular with the hooke normal model.
void writeLammpsInput(const Options& o, const Derived& d, const std::string& style) {
  std::ofstream f = open(o.out + "." + style + ".lmp");
  const std::string L = num(d.side), r = num(d.radius), hi = num(d.side - d.radius);
  const std::string data = o.out + ".data";
  const std::string dataName = data.substr(data.find_last_of('/') + 1);  // read relative to the run directory
  const double mu = o.friction ? o.mu : 0.0;
  f << "# " << o.name << ", " << style << ": written by fracviz_dense_scene (bench/dense_scene.cpp)\n"
    << "# kn = " << num(o.k) << " N/m, c = " << num(o.c) << " N s/m (fracviz linear law R = k zeta + c zeta', R >= 0),"
    << " friction " << (o.friction ? "mu = " + num(o.mu) : std::string("off")) << "\n"
    << "units           si\natom_style      sphere\nboundary        f f f\ncomm_modify     vel yes\n"
    << "read_data       " << dataName << "\n";
  // The walls are the box faces: fracviz's walls at 0 and L on every axis.
  std::string pair, wall;
  if (style == "hooke") {
    // Normal damping force m_eff gamma_n v_n: gamma_n = c / m_eff, m_eff = m/2 for a pair, m for a wall.
    // Tangential: kt = 2/7 kn, gamma_t = gamma_n / 2 (LAMMPS' NULL defaults), dampflag 1 when friction
    // is on; off: xmu = 0 and gamma_t = 0 (no tangential force; the shear history is still kept).
    const auto params = [&](double gamma) {
      return num(o.k) + ' ' + num(d.kt) + ' ' + num(gamma) + ' ' + num(o.friction ? gamma / 2 : 0.0) + ' ' + num(mu) +
             (o.friction ? " 1" : " 0") + " limit_damping";
    };
    pair = "pair_style      gran/hooke/history " + params(d.gammaPair) + "\npair_coeff      * *\n";
    wall = "hooke/history " + params(d.gammaWall);
  } else {
    // damping velocity: eta_n = eta_n0 = c for pairs and walls alike (fracviz's c is a force per velocity).
    // Tangential damping eta_t = x_gamma_t eta_n: 1/2 as gran/hooke's default gamma_t = gamma_n / 2.
    // Friction off: x_gamma_t = 0, mu = 0 (kt stays 2/7 kn: kt = 0 makes the history rescaling divide by 0).
    const std::string model = "hooke " + num(o.k) + ' ' + num(o.c) + " tangential linear_history " + num(d.kt) + ' ' +
                              (o.friction ? "0.5 " : "0 ") + num(mu) + " damping velocity limit_damping";
    pair = "pair_style      granular\npair_coeff      * * " + model + "\n";
    wall = "granular " + model;
  }
  f << pair;
  for (const char* axis : {"x", "y", "z"})
    f << "fix             wall" << axis << " all wall/gran " << wall << ' ' << axis << "plane 0 " << L << '\n';
  f << "fix             gravity all gravity 9.81 vector 0 0 -1\n"
    << "fix             integrate all nve/sphere\n"
    << "neighbor        " << short6(o.skin * o.diameter) << " bin\n"
    << "neigh_modify    delay 0 every 1 check yes\n"
    << "timestep        " << num(o.dt) << '\n'
    << "thermo_style    custom step atoms ke\n"
    << "thermo          " << o.steps << '\n'
    << "run             " << o.steps << '\n'
    // After the timed run: contacts at the end. contact/atom counts the overlapping pairs of each atom
    // (their sum is twice the pairs); an atom touches a wall when it is closer than its radius.
    << "compute         contacts all contact/atom\n"
    << "compute         pairContacts all reduce sum c_contacts\n"
    << "variable        atWall atom \"(x<" << r << ")+(x>" << hi << ")+(y<" << r << ")+(y>" << hi << ")+(z<" << r
    << ")+(z>" << hi << ")\"\n"
    << "compute         wallContacts all reduce sum v_atWall\n"
    << "variable        meanPair equal c_pairContacts/atoms\n"
    << "variable        walls equal c_wallContacts\n"
    << "thermo_style    custom step atoms ke v_meanPair v_walls\n"  // invokes the computes: current for print
    << "run             0 post no\n"
    << "print           \"contacts: pair contacts per sphere ${meanPair}, wall contacts ${walls}\"\n";
  finish(f, o.out + "." + style + ".lmp");
}

void writeParams(const Options& o, const Derived& d, std::size_t count) {
  std::ofstream f = open(o.out + ".params");
  f << "name=" << o.name << "\nn=" << o.n << "\nspheres=" << count << "\nlaw=" << o.law
    << "\nfriction=" << (o.friction ? "on" : "off") << "\nsteps=" << o.steps << "\ndt=" << num(o.dt)
    << "\ndiameter=" << num(o.diameter) << "\ndensity=" << num(o.density) << "\nspacing=" << num(d.spacing)
    << "\nbox=" << num(d.side) << "\nmass=" << num(d.mass) << "\nk=" << num(o.k) << "\nc=" << num(o.c)
    << "\nfractional_c=" << num(d.fractionalC) << "\na=" << num(o.a) << "\nmemory=" << o.memory
    << "\nmu=" << num(o.mu) << "\njitter=" << num(o.jitter) << "\nseed=" << o.seed
    << "\ntc_pair=" << num(d.tcPair) << "\ntc_wall=" << num(d.tcWall) << "\nsteps_per_collision_pair="
    << num(d.tcPair / o.dt) << "\nsteps_per_collision_wall=" << num(d.tcWall / o.dt)
    << "\ndamping_ratio_pair=" << num(d.zetaPair) << "\ndamping_ratio_wall=" << num(d.zetaWall)
    << "\nrestitution_pair=" << num(d.ePair) << "\ngamma_n_pair=" << num(d.gammaPair)
    << "\ngamma_n_wall=" << num(d.gammaWall) << "\nkt=" << num(d.kt) << "\nskin=" << short6(o.skin * o.diameter) << '\n';
  finish(f, o.out + ".params");
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    const Derived d = derive(o);
    const std::vector<Sphere> spheres = lattice(o, d.spacing);
    writeFracviz(o, d, spheres);
    if (o.law == "linear") {
      writeLammpsData(o, d, spheres);
      writeLammpsInput(o, d, "hooke");
      writeLammpsInput(o, d, "granular");
    }
    writeParams(o, d, spheres.size());
    if (o.law == "linear")
      std::printf("%s: %zu spheres, m = %.6g kg, t_c = %.4g s (%.1f steps) pair, %.4g s (%.1f steps) wall, e_pair = %.3f\n",
                  o.name.c_str(), spheres.size(), d.mass, d.tcPair, d.tcPair / o.dt, d.tcWall, d.tcWall / o.dt, d.ePair);
    else
      std::printf("%s: %zu spheres, m = %.6g kg, fractional k = %.6g, c = %.6g, a = %.4g: time scale sqrt(m_eff/k) = %.4g s\n",
                  o.name.c_str(), spheres.size(), d.mass, o.k, d.fractionalC, o.a, std::sqrt(d.pairMass / o.k));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fracviz_dense_scene: %s\n", e.what());
    return 2;
  }
}
