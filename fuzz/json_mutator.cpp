// A structure-aware mutator for fuzz_scene_loader (fuzz/README.md). Byte mutations of a scene
// mostly break its JSON, so half of the mutations parse the input and change one node: a number to
// an edge value or another magnitude, a string to a key or value of the scene format (or a long,
// unicode or reserved one), an object or array by removing, duplicating or adding members, any node
// by a copy of another node of the document (a crossover inside the scene, e.g. a particle list
// into a variant's patch) or by wrapping it one level deeper. The other half, and every input that
// is not JSON, go to libFuzzer's own byte mutations (with the dictionary fuzz/scene.dict).
#include "engine/laws/LawRegistry.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t maxSize);

namespace {

using nlohmann::json;

// The scene format's keys (docs/scenes.md, docs/figures.md).
constexpr const char* kKeys[] = {
    "name", "description", "variants", "set", "sweep", "values", "count", "time", "step", "duration", "gravity", "collision",
    "locateTolerance", "decayThreshold", "touchTolerance", "laws", "spheres", "walls", "type", "k", "c", "a",
    "scheme", "allowTension", "k1", "k2", "friction", "staticCoefficient", "dynamicCoefficient", "velocityDecay",
    "eps1", "eps2", "direction", "rollingLever", "particles", "id", "radius", "mass", "density", "position",
    "velocity", "omega", "point", "normal", "output", "every", "everyTime", "events", "vtk", "hdf5", "flushEvery",
    "trace", "localFrame", "figures", "labels", "particle", "width", "height", "study", "column", "speed",
    "counts", "from", "to", "timeStep", "maxTime", "calibration", "collisionalTime", "restitution", "rule",
    "slope", "ceiling", "elasticBelow"};
constexpr std::size_t kKeyCount = sizeof kKeys / sizeof kKeys[0];

// Values the format gives a meaning, and strings that make good trouble as names.
const std::vector<std::string>& strings() {
  static const std::vector<std::string> list = [] {
    std::vector<std::string> s{"event-driven", "vector", "per-component", "constant", "scale", "derivative", "column",
                               "fig2_fractional_alpha", "fig3_maps", "fig4_laws", "fig5_column",
                               "fig6_trajectories", "fig7_velocities", "fig8_timeline", "", ".", "..", "a/b",
                               "summary.json", "summary.json.partial", "figures", "base", "a,b", "a\"b", "a\nb",
                               "\xc3\xa9t\xc3\xa9", "\xe5\x90\x8d\xe5\x89\x8d", std::string("a\0b", 3), "a=0.3",
                               "-", "_", "+"};
    for (const char* k : kKeys) s.emplace_back(k);
    for (const LawSpec& law : lawRegistry()) {  // every law's type, parameter names and choices
      s.push_back(law.type);
      for (const LawParameter& p : law.parameters) {
        s.push_back(p.name);
        s.insert(s.end(), p.choices.begin(), p.choices.end());
      }
    }
    s.push_back(std::string(255, 'n'));
    s.push_back(std::string(256, 'n'));
    s.push_back(std::string(1000, 'x'));
    return s;
  }();
  return list;
}

constexpr std::array kEdgeNumbers{0.0,     -0.0,     1.0,        -1.0,        2.0,     0.5,    1e-9,
                                              1e-3,    1e3,      999.0,      1000.0,      1001.0,  1e308,  -1e308,
                                              1.7976931348623157e308,    5e-324,      2.2250738585072014e-308,
                                              2147483647.0,              2147483648.0, -2147483648.0,
                                              -2147483649.0,             4294967296.0, 1e-300,  1e300,  1.5,
                                              0.999999999, 1.000000001, 3.0};

class Mutator {
 public:
  explicit Mutator(unsigned seed) : rng_(seed) {}

  // One structural change to `doc`; false if nothing was changed.
  bool mutate(json& doc) {
    std::vector<json*> nodes;
    collect(doc, nodes, 0);
    if (nodes.empty()) return false;
    json& node = *nodes[pick(nodes.size())];
    switch (pick(10)) {
      case 0: return replaceWithCopy(node, nodes);
      case 1: return wrap(node);
      case 2: node = scalar(); return true;
      default: break;
    }
    if (node.is_number()) return mutateNumber(node);
    if (node.is_string()) { node = strings()[pick(strings().size())]; return true; }
    if (node.is_object()) return mutateObject(node, nodes);
    if (node.is_array()) return mutateArray(node, nodes);
    node = scalar();
    return true;
  }

 private:
  std::size_t pick(std::size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_); }

  void collect(json& j, std::vector<json*>& out, int depth) {
    out.push_back(&j);
    if (depth > 64) return;
    if (j.is_object())
      for (auto& [key, value] : j.items()) collect(value, out, depth + 1);
    else if (j.is_array())
      for (json& value : j) collect(value, out, depth + 1);
  }

  json scalar() {
    switch (pick(6)) {
      case 0: return nullptr;
      case 1: return pick(2) == 0;
      case 2: return json::object();
      case 3: return json::array();
      case 4: return strings()[pick(strings().size())];
      default: return kEdgeNumbers[pick(kEdgeNumbers.size())];
    }
  }

  bool mutateNumber(json& node) {
    const double x = node.get<double>();
    switch (pick(6)) {
      case 0: node = kEdgeNumbers[pick(kEdgeNumbers.size())]; break;
      case 1: node = x * std::pow(10.0, static_cast<double>(pick(601)) - 300.0); break;  // another magnitude
      case 2: node = -x; break;
      case 3: node = static_cast<std::int64_t>(std::isfinite(x) && std::abs(x) < 9e18 ? x : 0) + (pick(2) ? 1 : -1); break;
      case 4: node = std::nextafter(x, pick(2) ? 1e308 : -1e308); break;
      default: node = static_cast<std::int64_t>(pick(2000)) - 5; break;  // small integers: ids, counts
    }
    if (node.is_number_float() && !std::isfinite(node.get<double>())) node = 1e308;
    return true;
  }

  bool mutateObject(json& node, const std::vector<json*>& nodes) {
    if (!node.empty() && pick(3) == 0) {  // remove a member
      auto it = node.begin();
      std::advance(it, static_cast<std::ptrdiff_t>(pick(node.size())));
      node.erase(it);
      return true;
    }
    const std::string key = kKeys[pick(kKeyCount)];
    node[key] = pick(2) ? *nodes[pick(nodes.size())] : scalar();  // add or replace a member
    return true;
  }

  bool mutateArray(json& node, const std::vector<json*>& nodes) {
    switch (pick(4)) {
      case 0:
        if (node.empty()) return false;
        node.erase(node.begin() + static_cast<std::ptrdiff_t>(pick(node.size())));
        return true;
      case 1:
        if (node.empty()) return false;
        node.push_back(json(node[pick(node.size())]));  // duplicate an element (ids, names, pairs)
        return true;
      case 2: node.push_back(*nodes[pick(nodes.size())]); return true;
      default: node.push_back(scalar()); return true;
    }
  }

  bool replaceWithCopy(json& node, const std::vector<json*>& nodes) {
    const json copy = *nodes[pick(nodes.size())];  // a copy first: the source may be inside `node`
    node = copy;
    return true;
  }

  bool wrap(json& node) {
    json inner = std::move(node);
    if (pick(2)) {
      node = json::array({std::move(inner)});
    } else {
      node = json::object();
      node[kKeys[pick(kKeyCount)]] = std::move(inner);
    }
    return true;
  }

  std::minstd_rand rng_;
};

}  // namespace

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t maxSize, unsigned int seed) {
  if (seed % 2 == 0) return LLVMFuzzerMutate(data, size, maxSize);
  json doc = json::parse(data, data + size, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) return LLVMFuzzerMutate(data, size, maxSize);
  Mutator mutator(seed);
  std::string text;
  try {
    if (!mutator.mutate(doc)) return LLVMFuzzerMutate(data, size, maxSize);
    text = doc.dump(-1, ' ', false, json::error_handler_t::replace);
  } catch (const json::exception&) {
    return LLVMFuzzerMutate(data, size, maxSize);
  }
  if (text.size() > maxSize) return LLVMFuzzerMutate(data, size, maxSize);
  std::memcpy(data, text.data(), text.size());
  return text.size();
}
