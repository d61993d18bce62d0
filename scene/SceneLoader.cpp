#include "scene/SceneLoader.hpp"

#include "engine/laws/LawRegistry.hpp"
#include "engine/world/LinkedCells.hpp"
#include "scene/ColumnStudy.hpp"
#include "scene/FrictionReader.hpp"
#include "scene/JsonReader.hpp"
#include "scene/WorldBuilder.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>

namespace fracviz {
namespace {

using nlohmann::json;

// ---- names ---------------------------------------------------------------------------------------

bool isNameOf(const std::string& s, std::string_view punctuation) {
  return !s.empty() && s != "." && s != ".." && std::all_of(s.begin(), s.end(), [&](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) || punctuation.find(ch) != std::string_view::npos;
  });
}

// Scene and variant names are directory names (output/<scene>/<variant>/): NAME_MAX bytes at most.
constexpr std::size_t maxNameLength = 255;

void checkNameLength(const JsonReader& reader, const std::string& name) {
  if (name.size() > maxNameLength)
    reader.fail("must be at most " + std::to_string(maxNameLength) + " characters long (it names a directory; " +
                std::to_string(name.size()) + " given)");
}

// ---- laws ----------------------------------------------------------------------------------------

// A law of the registry (engine/laws/LawRegistry.hpp): each declared parameter read and checked as
// the law declares it, then the law's rules between them. duration: the run's (LawContext).
// The reader's own check for the interval, so that the messages say "must be > 0" or ">= 0" where
// the interval is a half line, as every other key's do.
double readNumber(const JsonReader& r, const LawParameter& p) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (p.low == -inf && p.high == inf) return r.number();
  if (p.low == 0 && p.high == inf) return p.lowClosed ? r.nonNegative() : r.positive();
  return r.inInterval(p.low, p.lowClosed, p.high, p.highClosed);
}

double readValue(const JsonReader& r, const LawParameter& p) {
  switch (p.kind) {
    case LawParameter::Kind::Number: return readNumber(r, p);
    case LawParameter::Kind::Flag: return r.boolean() ? 1.0 : 0.0;
    case LawParameter::Kind::Choice: break;
  }
  const json& v = r.value();
  if (v.is_string())
    for (std::size_t k = 0; k < p.choices.size(); ++k)
      if (v.get<std::string>() == p.choices[k]) return static_cast<double>(k);
  std::string expected = "must be one of ";
  for (std::size_t k = 0; k < p.choices.size(); ++k) expected += (k ? ", " : "") + p.choices[k];
  r.fail(expected);
}

std::shared_ptr<const NormalLaw> parseLaw(JsonReader r, double duration) {
  r.expectObject();
  const JsonReader typeReader = r.required("type");
  const json& t = typeReader.value();
  const LawSpec* spec = t.is_string() ? findLaw(t.get<std::string>()) : nullptr;
  if (!spec) typeReader.fail("must be one of " + lawTypeList());

  LawValues values;
  std::map<std::string, JsonReader> readers;
  for (const LawParameter& p : spec->parameters) {
    std::optional<JsonReader> reader;
    if (p.required)
      reader = r.required(p.name);
    else
      reader = r.optional(p.name);
    if (reader) {
      values.set(p.name, readValue(*reader, p));
      readers.emplace(p.name, *reader);
    } else if (p.fallback) {
      values.set(p.name, *p.fallback);
    }
  }
  if (spec->rules)
    if (const auto broken = spec->rules(values)) readers.at(broken->parameter).fail(broken->expected);
  r.finish();
  return spec->make(values, LawContext{duration});
}

// ---- bodies --------------------------------------------------------------------------------------

// Where element i of a list is in the scene, for messages: built when needed, since a string per
// sphere is a large part of the loader's memory for a large scene.
std::string elementPath(const std::string& list, std::size_t i) { return list + "[" + std::to_string(i) + "]"; }

// Ids: explicit positive integers or the default index + 1, unique within `list` (the ids seen
// so far, each with its element's index).
int parseId(JsonReader& body, std::size_t index, const JsonReader& list, std::unordered_map<int, std::size_t>& seen) {
  int id = static_cast<int>(index) + 1;
  const auto idReader = body.optional("id");
  if (idReader) {
    id = idReader->integer();
    if (id <= 0) idReader->fail("must be a positive integer");
  }
  const auto [it, inserted] = seen.emplace(id, index);
  if (!inserted) {
    const std::string other = elementPath(list.path(), it->second);
    if (idReader) idReader->fail("must be unique (" + other + " has the same id)");
    body.failWith("id defaults to " + std::to_string(id) + " (index + 1), which " + other +
                  " already uses; give an explicit unique id");
  }
  return id;
}

struct Bodies {
  std::vector<Sphere> spheres;
  MotionState initial;
};

Bodies parseParticles(JsonReader list) {
  const std::size_t count = list.size();
  if (count == 0) list.fail("expected a non-empty array");
  Bodies out;
  out.spheres.reserve(count);
  const auto n = static_cast<Eigen::Index>(count);
  out.initial.t = 0;
  out.initial.position.setZero(3, n);
  out.initial.velocity.setZero(3, n);
  out.initial.omega.setZero(3, n);
  std::unordered_map<int, std::size_t> ids;
  ids.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    JsonReader p = list.element(i);
    p.expectObject();
    const int id = parseId(p, i, list, ids);
    const double radius = p.required("radius").positive();
    const bool hasMass = p.has("mass"), hasDensity = p.has("density");
    const auto massReader = p.optional("mass");
    const auto densityReader = p.optional("density");
    if (hasMass && hasDensity) p.failWith("give either mass or density, not both");
    if (!hasMass && !hasDensity) throw SceneError(p.pathOf("mass") + ": required key is missing (or give density)");
    const double mass = hasMass ? massReader->positive()
                                : 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * densityReader->positive();
    // Each number is finite and > 0, but what is made of them can overflow or underflow.
    if (!(std::isfinite(mass) && mass > 0))
      densityReader->fail("must give a finite mass 4/3 pi r^3 rho > 0 with radius " + formatNumber(radius) +
                          " (the mass is " + formatNumber(mass) + ")");
    if (const double inertia = Sphere::solid(id, radius, mass).inertia; !(std::isfinite(inertia) && inertia > 0))
      p.failWith("the moment of inertia 2/5 m r^2 is " + formatNumber(inertia) + " (radius " + formatNumber(radius) +
                 ", mass " + formatNumber(mass) + "); must be finite and > 0");
    const auto k = static_cast<Eigen::Index>(i);
    out.initial.position.col(k) = p.required("position").vector3();
    if (const auto v = p.optional("velocity")) out.initial.velocity.col(k) = v->vector3();
    if (const auto w = p.optional("omega")) out.initial.omega.col(k) = w->vector3();
    p.finish();
    out.spheres.push_back(Sphere::solid(id, radius, mass));
  }
  return out;
}

std::vector<Wall> parseWalls(JsonReader list) {
  std::vector<Wall> walls;
  std::unordered_map<int, std::size_t> ids;
  const std::vector<JsonReader> items = list.elements();
  for (std::size_t k = 0; k < items.size(); ++k) {
    JsonReader w = items[k];
    w.expectObject();
    Wall wall;
    wall.id = parseId(w, k, list, ids);
    wall.point = w.required("point").vector3();
    const JsonReader normalReader = w.required("normal");
    const Vec3 normal = normalReader.vector3();
    // Scaled by its largest component first: norm() overflows for components near 1e308 (a zero
    // normal then) and underflows or loses its precision for subnormal ones (fuzz/README.md).
    const double largest = normal.cwiseAbs().maxCoeff();
    if (!(largest > 0)) normalReader.fail("must be non-zero");
    wall.normal = (normal / largest).normalized();
    w.finish();
    walls.push_back(wall);
  }
  return walls;
}

std::vector<std::pair<int, int>> parseTrace(JsonReader list, const std::vector<Sphere>& spheres) {
  std::vector<std::pair<int, int>> trace;
  // Sets, not scans of the lists: a trace of every pair of a few hundred spheres has tens of thousands.
  std::set<int> ids;
  for (const Sphere& s : spheres) ids.insert(s.id);
  std::map<std::pair<int, int>, std::size_t> seen;  // the pair, smaller id first -> its index
  for (const JsonReader& item : list.elements()) {
    if (!item.value().is_array() || item.value().size() != 2) item.fail("expected a pair of particle ids");
    const std::vector<JsonReader> pairIds = item.elements();
    int pair[2] = {0, 0};
    for (int e = 0; e < 2; ++e) {
      pair[e] = pairIds[static_cast<std::size_t>(e)].integer();
      if (!ids.contains(pair[e])) pairIds[static_cast<std::size_t>(e)].fail("must be the id of a particle");
    }
    if (pair[0] == pair[1]) item.fail("must name two different particles");
    const auto [earlier, added] = seen.emplace(std::minmax(pair[0], pair[1]), trace.size());
    if (!added) item.fail("repeats " + list.path() + "[" + std::to_string(earlier->second) + "]");
    trace.emplace_back(pair[0], pair[1]);
  }
  return trace;
}

// Bodies overlapping at t = 0 by more than touchTolerance x the smaller radius of the two.
void checkInitialOverlaps(const Bodies& bodies, const std::vector<Wall>& walls, double touchTolerance) {
  std::vector<double> radius;
  for (const Sphere& s : bodies.spheres) radius.push_back(s.radius);
  auto amount = [](double overlap) {
    std::ostringstream os;
    os << overlap;
    return os.str();
  };
  LinkedCells cells;
  std::vector<std::pair<int, int>> pairs;
  cells.findPairs(bodies.initial.position, radius, 0.0, pairs);
  // Report the pair whose later particle comes first in the file (then the earliest partner).
  std::optional<std::pair<int, int>> worst;  // (later, earlier)
  double worstOverlap = 0;
  for (auto [i, j] : pairs) {
    const double dist = (bodies.initial.position.col(j) - bodies.initial.position.col(i)).norm();
    const double overlap = radius[i] + radius[j] - dist;
    if (!(overlap > touchTolerance * std::min(radius[i], radius[j]))) continue;
    const std::pair<int, int> key{std::max(i, j), std::min(i, j)};
    if (!worst || key < *worst) {
      worst = key;
      worstOverlap = overlap;
    }
  }
  if (worst)
    throw SceneError(elementPath("particles", static_cast<std::size_t>(worst->first)) + ".position: overlaps particle " +
                     std::to_string(bodies.spheres[worst->second].id) + " by " + amount(worstOverlap) + " m at t = 0");
  for (std::size_t i = 0; i < bodies.spheres.size(); ++i)
    for (const Wall& w : walls) {
      const double overlap = radius[i] - w.distance(bodies.initial.position.col(static_cast<Eigen::Index>(i)));
      if (overlap > touchTolerance * radius[i])
        throw SceneError(elementPath("particles", i) + ".position: overlaps wall " + std::to_string(w.id) + " by " +
                         amount(overlap) + " m at t = 0");
    }
}

// ---- one run -------------------------------------------------------------------------------------

// Whatever else the engine's constructor checks of the laws and settings (a fractional memory that
// cannot be built at this step), asked of an engine with the walls and no spheres: the spheres'
// checks are the loader's own (above), and an engine of every sphere would be built only to be
// thrown away, as large as the run's and while the scene's document is held.
void checkEngineAccepts(const RunSpec& run) {
  RunSpec probe;
  probe.walls = run.walls;
  probe.initial.t = run.initial.t;  // and no columns
  probe.laws = run.laws;
  probe.settings = run.settings;
  probe.engine = run.engine;
  probe.skin = run.skin;
  try {
    buildSimulation(probe);
  } catch (const std::invalid_argument& e) {
    throw SceneError(std::string("the engine rejects this scene: ") + e.what());
  }
}

struct Header {
  std::string name, description;
};

RunSpec parseRun(const json& document, Header& header) {
  JsonReader root(document, "");
  root.expectObject();
  const JsonReader nameReader = root.required("name");
  header.name = nameReader.string();
  if (!isNameOf(header.name, "_-")) nameReader.fail("must be a non-empty name of letters, digits, _ and -");
  checkNameLength(nameReader, header.name);
  if (const auto d = root.optional("description")) header.description = d->string();
  root.optional("variants");  // resolved by parseScene

  RunSpec run;
  JsonReader time = root.required("time");
  time.expectObject();
  run.settings.timeStep = time.required("step").positive();
  const JsonReader durationReader = time.required("duration");
  run.duration = durationReader.positive();
  if (run.duration < run.settings.timeStep)
    durationReader.fail("must be >= time.step (" + formatNumber(run.settings.timeStep) + ")");
  time.finish();

  if (const auto g = root.optional("gravity")) run.settings.gravity = g->vector3();
  if (auto collision = root.optional("collision")) {
    collision->expectObject();
    if (const auto x = collision->optional("locateTolerance")) run.settings.locateTolerance = x->inInterval(0, false, 1e-3, true);
    if (const auto x = collision->optional("decayThreshold")) run.settings.decayThreshold = x->inInterval(0, false, 1, false);
    if (const auto x = collision->optional("touchTolerance")) run.settings.touchTolerance = x->inInterval(0, true, 1e-3, true);
    if (const auto x = collision->optional("overlapBeyondRadius")) run.overlapBeyondRadiusFails = x->oneOf({"warn", "error"}) == 1;
    collision->finish();
  }

  if (auto engine = root.optional("engine")) {
    engine->expectObject();
    const JsonReader type = engine->required("type");
    const json& t = type.value();
    if (!t.is_string() || (t != "event" && t != "packing")) type.fail("must be one of event, packing");
    run.engine = t == "packing" ? EngineKind::Packing : EngineKind::Event;
    if (const auto skin = engine->optional("skin")) {
      if (run.engine != EngineKind::Packing) skin->failWith("is a setting of the packing engine (engine.type \"packing\")");
      run.skin = skin->positive();
    }
    engine->finish();
  }

  JsonReader laws = root.required("laws");
  laws.expectObject();
  run.laws.spheres = parseLaw(laws.required("spheres"), run.duration);
  const auto wallLaw = laws.optional("walls");
  run.laws.walls = wallLaw ? parseLaw(*wallLaw, run.duration) : run.laws.spheres;
  laws.finish();
  if (auto friction = root.optional("friction")) {
    friction->expectObject();
    run.laws.sphereFriction = parseFriction(friction->required("spheres"));
    const auto walls = friction->optional("walls");
    run.laws.wallFriction = walls ? parseFriction(*walls) : run.laws.sphereFriction;
    friction->finish();
  }

  Bodies bodies = parseParticles(root.required("particles"));
  if (const auto w = root.optional("walls")) run.walls = parseWalls(*w);

  if (auto output = root.optional("output")) {
    output->expectObject();
    const auto every = output->optional("every");
    const auto everyTime = output->optional("everyTime");
    if (every && everyTime) output->failWith("give either every or everyTime, not both");
    if (every) {
      run.every = every->integer();
      if (run.every < 1) every->fail("must be an integer >= 1");
    }
    if (everyTime) run.everyTime = everyTime->positive();
    if (const auto events = output->optional("events")) run.eventFrames = events->boolean();
    if (const auto vtk = output->optional("vtk")) run.vtk = vtk->boolean();
    if (const auto format = output->optional("vtkFormat"))
      run.vtkFormat = format->oneOf({"vtp", "vtu"}) == 0 ? VtkFormat::PolyData : VtkFormat::UnstructuredGrid;
    if (const auto hdf5 = output->optional("hdf5")) run.hdf5 = hdf5->boolean();
    if (const auto flush = output->optional("flushEvery")) {
      run.flushEvery = flush->integer();
      if (run.flushEvery < 1) flush->fail("must be an integer >= 1");
    }
    if (const auto trace = output->optional("trace")) run.trace = parseTrace(*trace, bodies.spheres);
    if (const auto particles = output->optional("particles")) run.particleSeries = particles->boolean();
    if (const auto frames = output->optional("localFrame")) {
      if (run.engine == EngineKind::Packing)
        frames->failWith("is not written by the packing engine (engine.type \"packing\")");
      run.localFrames = parseTrace(*frames, bodies.spheres);
    }
    if (const auto listed = output->optional("summaryCollisions")) run.summaryCollisions = listed->boolean();
    output->finish();
  } else {
    // No output block: a scene written without thinking of its files gets a movie's worth of frames,
    // not one per step (a 0.01 s scene at 1e-6 s would write ten thousand frames of each kind).
    run.everyTime = run.duration / RunSpec::defaultFrameCount;
    run.eventFrames = false;
  }
  root.finish();

  checkInitialOverlaps(bodies, run.walls, run.settings.touchTolerance);
  run.spheres = std::move(bodies.spheres);
  run.initial = std::move(bodies.initial);
  checkEngineAccepts(run);
  return run;
}

// ---- variants ------------------------------------------------------------------------------------

struct Variant {
  std::string path;  // variants[i]
  std::string name, description;
  json patch = json::object();
};

// A variant's "sweep": {"laws.spheres.a": {"values": [...]} or {"from", "to", "count"}, ...}, one
// variant per value (per combination, for several keys, the first key slowest). Each is named
// `<name>_<key>=<value>` (key: the path's last part), described `<description>, <key> = <value>`,
// and patched with its `set`, then the values at their paths.
constexpr std::size_t maxSweepVariants = 10000;

std::string sweepText(const json& value) {
  if (value.is_number()) return formatNumber(value.get<double>());
  if (value.is_string()) return value.get<std::string>();
  return value.dump();
}

std::vector<Variant> expandSweep(JsonReader sweep, const Variant& v) {
  sweep.expectObject();
  if (sweep.value().empty()) sweep.fail("expected at least one \"path.to.key\": {\"values\": [...]} or {\"from\", \"to\", \"count\"}");
  struct Axis {
    std::vector<std::string> path;  // the keys, outermost first
    std::vector<json> values;
  };
  std::vector<Axis> axes;
  std::size_t combinations = 1;
  for (const auto& [key, spec] : sweep.value().items()) {
    JsonReader r = sweep.required(key);
    Axis axis;
    std::string part;
    for (std::istringstream parts(key); std::getline(parts, part, '.');) {
      if (part.empty()) r.failWith("the key must be a path of names separated by dots, e.g. laws.spheres.a");
      axis.path.push_back(part);
    }
    if (axis.path.empty()) r.failWith("the key must be a path of names separated by dots, e.g. laws.spheres.a");
    for (const char* reserved : {"name", "description", "variants", "sweep"})
      if (axis.path.front() == reserved) r.failWith(std::string("cannot sweep ") + reserved + " (it describes the scene, not a run)");
    r.expectObject();
    if (auto values = r.optional("values")) {
      for (JsonReader e : values->elements()) {
        if (e.value().is_null() || e.value().is_structured()) e.fail("expected a number, a string or true/false");
        axis.values.push_back(e.value());
      }
      if (axis.values.empty()) values->fail("expected a non-empty array");
      for (const char* other : {"from", "to", "count"})
        if (r.has(other)) r.failWith(std::string("give either values or from, to and count, not both (") + other + ")");
    } else {
      const double from = r.required("from").number(), to = r.required("to").number();
      JsonReader countReader = r.required("count");
      const int count = countReader.integer();
      if (count < 2 || static_cast<std::size_t>(count) > maxSweepVariants)
        countReader.fail("must be an integer from 2 to " + std::to_string(maxSweepVariants));
      for (int k = 0; k < count; ++k)  // the last one is `to` exactly
        axis.values.push_back(k == count - 1 ? to : from + (to - from) * k / (count - 1));
    }
    r.finish();
    combinations *= axis.values.size();
    if (combinations > maxSweepVariants)
      sweep.failWith("gives more than " + std::to_string(maxSweepVariants) + " variants");
    axes.push_back(std::move(axis));
  }
  std::vector<Variant> out;
  for (std::size_t n = 0; n < combinations; ++n) {
    Variant one = v;
    std::size_t rest = n;
    std::vector<std::size_t> pick(axes.size());
    for (std::size_t a = axes.size(); a-- > 0;) {
      pick[a] = rest % axes[a].values.size();
      rest /= axes[a].values.size();
    }
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const json& value = axes[a].values[pick[a]];
      json* at = &one.patch;
      for (const std::string& key : axes[a].path) {
        if (!at->is_object()) *at = json::object();
        at = &(*at)[key];
      }
      *at = value;
      const std::string& key = axes[a].path.back();
      one.name += "_" + key + "=" + sweepText(value);
      one.description += (one.description.empty() ? "" : ", ") + key + " = " + sweepText(value);
    }
    if (!isNameOf(one.name, "_.=+-"))
      throw SceneError(sweep.path() + ": the variant name " + one.name + " is not made of letters, digits and _ . = + -");
    out.push_back(std::move(one));
  }
  return out;
}

std::vector<Variant> parseVariants(JsonReader list) {
  const std::vector<JsonReader> items = list.elements();
  if (items.empty()) list.fail("expected a non-empty array (leave \"variants\" out to run the scene once)");
  std::vector<Variant> variants;
  std::map<std::string, std::string> names;
  for (JsonReader item : items) {
    item.expectObject();
    Variant v;
    v.path = item.path();
    const JsonReader nameReader = item.required("name");
    v.name = nameReader.string();
    if (!isNameOf(v.name, "_.=+-")) nameReader.fail("must be a non-empty name of letters, digits and _ . = + -");
    checkNameLength(nameReader, v.name);
    // Next to the variants' folders: summary.json (written as summary.json.partial first) and figures/.
    if (v.name == "summary.json" || v.name == "summary.json.partial") nameReader.fail("is reserved for the summary file");
    if (v.name == "checkpoint.h5" || v.name == "checkpoint.h5.partial") nameReader.fail("is reserved for the checkpoint file");
    if (v.name == "figures") nameReader.fail("is reserved for the figures folder");
    // Hidden names are the output folder's own (its marker .fracviz-run).
    if (v.name.front() == '.') nameReader.fail("must not begin with '.' (hidden names are reserved for fracviz's own files)");
    if (const auto d = item.optional("description")) v.description = d->string();
    if (auto set = item.optional("set")) {
      set->expectObject();
      for (const char* key : {"name", "description", "variants"})
        if (set->has(key))
          throw SceneError(set->pathOf(key) + ": cannot be set by a variant (it describes the scene, not a run)");
      v.patch = set->value();
    }
    std::vector<Variant> swept;
    if (auto sweep = item.optional("sweep")) swept = expandSweep(*sweep, v);
    item.finish();
    for (Variant& one : swept.empty() ? std::vector<Variant>{std::move(v)} : std::move(swept)) {
      if (one.name.size() > maxNameLength)
        throw SceneError(item.path() + ".sweep: the variant name " + one.name.substr(0, 40) + "... is longer than " +
                         std::to_string(maxNameLength) + " characters");
      if (const auto [it, inserted] = names.emplace(one.name, item.path()); !inserted && it->second != item.path())
        nameReader.fail("must be unique (" + it->second + " has the same name)");
      else if (!inserted)
        throw SceneError(item.path() + ".sweep: two of its values give the variant name " + one.name);
      variants.push_back(std::move(one));
    }
  }
  return variants;
}

std::string withSource(const std::string& source, const std::string& message) {
  return source.empty() ? message : source + ": " + message;
}

// Duplicate keys would silently keep the last value: reject them while parsing, naming the path.
// Nesting is limited too: nlohmann::json copies, compares, merges and prints values recursively, so
// a document nested a few ten thousand levels deep overflows the stack (found by fuzz/); a scene
// needs six levels. A SAX pass of its own before the document is built: nlohmann's parser with a
// callback (json::parse(text, callback)) scans the whole enclosing array at the end of every
// object, which made reading 216,000 particles quadratic (seconds).
class DuplicateKeyCheck {
 public:
  static constexpr std::size_t maxDepth = 100;

  bool null() { return element(); }
  bool boolean(bool) { return element(); }
  bool number_integer(json::number_integer_t) { return element(); }
  bool number_unsigned(json::number_unsigned_t) { return element(); }
  bool number_float(json::number_float_t value, const std::string& text) {
    element();
    // 1e-400 reads as 0: say what the file wrote, or a check would report "got 0".
    const std::string digits = text.substr(0, text.find_first_of("eE"));
    if (value == 0 && digits.find_first_of("123456789") != std::string::npos)
      throw SceneError(where() + ": " + text +
                       " is too small for a double (it underflows to 0; the smallest is about 4.9e-324)");
    return true;
  }
  bool string(std::string&) { return element(); }
  bool binary(json::binary_t&) { return element(); }
  bool start_object(std::size_t) { return open(false); }
  bool start_array(std::size_t) { return open(true); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(std::string& name) {
    Frame& top = frames_.back();
    top.key = name;
    if (!top.keys.insert(top.key).second) throw SceneError(path() + ": duplicate key (each key may appear once)");
    return true;
  }
  [[noreturn]] bool parse_error(std::size_t, const std::string&, const json::exception& e) { throw e; }

 private:
  struct Frame {
    bool array;
    std::set<std::string> keys;
    std::string key;
    long index;
  };
  bool element() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  bool open(bool array) {
    element();
    if (frames_.size() >= maxDepth) {
      std::string where = path();
      if (where.size() > 60) where = where.substr(0, 57) + "...";
      throw SceneError((where.empty() ? std::string("(document)") : where) + ": nested more than " +
                       std::to_string(maxDepth) + " levels deep (a scene needs a handful)");
    }
    frames_.push_back(Frame{array, {}, {}, -1});
    return true;
  }
  bool close() {
    if (!frames_.empty()) frames_.pop_back();
    return true;
  }
  std::string where() const {
    const std::string p = path();
    return p.empty() ? std::string("(document)") : p;
  }
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) p = f.array ? p + "[" + std::to_string(f.index) + "]" : memberPath(p, f.key);
    return p;
  }
  std::vector<Frame> frames_;
};

}  // namespace

// A study scene (docs/scenes.md, "Column studies"): a name, a description, the study's own keys.
SceneSpec parseStudy(const json& document) {
  JsonReader root(document, "");
  SceneSpec scene;
  const JsonReader nameReader = root.required("name");
  scene.name = nameReader.string();
  if (!isNameOf(scene.name, "_-")) nameReader.fail("must be a non-empty name of letters, digits, _ and -");
  checkNameLength(nameReader, scene.name);
  if (const auto d = root.optional("description")) scene.description = d->string();
  const JsonReader study = root.required("study");
  if (!study.value().is_string() || study.string() != "column") study.fail("must be \"column\" (the only study)");
  scene.column = parseColumnStudy(root);
  if (const auto figures = root.optional("figures")) scene.figures = parseFigures(*figures, scene);
  root.finish();
  return scene;
}

SceneSpec parseScene(json document, std::string sourceName) {
  try {
    JsonReader root(document, "");
    root.expectObject();
    if (document.contains("study")) return parseStudy(document);
    std::vector<Variant> variants;
    if (const auto list = root.optional("variants")) variants = parseVariants(*list);
    // The document becomes the scene without its variants and figures, in place: a copy of a large
    // scene's document (tens of MB for 64,000 spheres) is what the loader's peak memory would be.
    std::optional<json> figuresValue;
    if (document.contains("figures")) figuresValue = std::move(document["figures"]);
    document.erase("variants");
    document.erase("figures");

    SceneSpec scene;
    Header header;
    if (variants.empty()) {
      RunSpec run = parseRun(document, header);
      run.name = "base";
      run.description = header.description;
      run.resolved = std::move(document);
      scene.runs.push_back(std::move(run));
    }
    for (std::size_t k = 0; k < variants.size(); ++k) {
      const Variant& v = variants[k];
      // The last variant takes the document itself.
      json resolved = k + 1 == variants.size() ? std::move(document) : document;
      resolved.merge_patch(v.patch);
      try {
        RunSpec run = parseRun(resolved, header);
        run.name = v.name;
        run.description = v.description;
        run.resolved = std::move(resolved);
        scene.runs.push_back(std::move(run));
      } catch (const SceneError& e) {
        throw SceneError(v.path + " (" + v.name + "): " + e.what());
      }
    }
    scene.name = header.name;
    scene.description = header.description;
    if (figuresValue) scene.figures = parseFigures(JsonReader(*figuresValue, "figures"), scene);
    return scene;
  } catch (const SceneError& e) {
    throw SceneError(withSource(sourceName, e.what()));
  }
}


namespace {
// `size`: "3221225472 bytes" when the file says, "no end after N bytes read" for a device or a pipe.
std::string tooLarge(const std::string& source, const std::string& size) {
  return source + ": " + size + ", larger than the " + std::to_string(maxSceneFileBytes >> 20) +
         " MB a scene file may have (" + std::to_string(maxSceneFileBytes) + " bytes)";
}
}  // namespace

std::string readSceneText(const std::filesystem::path& file) {
  const std::string source = file.string();
  // open() and fstat() on what was opened, so that the reason given is the system's (a symbolic
  // link loop, a permission) and the file measured is the file read.
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int error = errno;
    if (error == ENOENT) throw SceneError(source + ": no such file");
    throw SceneError(source + ": cannot be opened for reading: " + std::strerror(error));
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0) throw SceneError(source + ": cannot be read: " + std::strerror(errno));
  if (S_ISDIR(info.st_mode)) throw SceneError(source + ": is a directory, expected a scene file");
  if (S_ISREG(info.st_mode) && static_cast<std::uintmax_t>(info.st_size) > maxSceneFileBytes)
    throw SceneError(tooLarge(source, std::to_string(info.st_size) + " bytes"));
  // A device or a pipe has no size to check first: read until the cap is passed.
  std::string text;
  if (S_ISREG(info.st_mode)) text.reserve(static_cast<std::size_t>(info.st_size));
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw SceneError(source + ": cannot be read: " + std::strerror(errno));
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > maxSceneFileBytes)
      throw SceneError(tooLarge(source, "no end after " + std::to_string(maxSceneFileBytes) + " bytes read"));
  }
  return text;
}

namespace {
json parseDocument(const std::string& text, const std::string& sourceName) {
  json document;
  // nlohmann's reader takes a NUL byte for the end of the input and ignores what follows it; JSON
  // text cannot hold one (in a string it must be written \u0000), so the file is not a scene.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw SceneError(withSource(sourceName, "malformed JSON: a NUL byte at byte " + std::to_string(nul) + " (line " +
                                                std::to_string(1 + std::count(text.begin(), text.begin() +
                                                    static_cast<std::ptrdiff_t>(nul), '\n')) +
                                                "); a scene file is JSON text"));
  try {
    DuplicateKeyCheck check;
    json::sax_parse(text, &check);
    document = json::parse(text);
  } catch (const SceneError& e) {
    throw SceneError(withSource(sourceName, e.what()));
  } catch (const json::exception& e) {
    // nlohmann's what() starts with "[json.exception.parse_error.101] parse error at line 2, column 7: ..."
    std::string what = e.what();
    if (what.starts_with("[")) what.erase(0, std::min(what.size(), what.find("] ") + 2));
    throw SceneError(withSource(sourceName, "malformed JSON: " + printable(what)));  // it quotes the file
  }
  return document;
}
}  // namespace

SceneSpec parseSceneText(const std::string& text, std::string sourceName) {
  json document = parseDocument(text, sourceName);
  return parseScene(std::move(document), std::move(sourceName));
}

SceneSpec loadScene(const std::filesystem::path& file) {
  // The text is let go before the document is validated: both at once would be the loader's peak.
  json document = parseDocument(readSceneText(file), file.string());
  return parseScene(std::move(document), file.string());
}

}  // namespace fracviz
