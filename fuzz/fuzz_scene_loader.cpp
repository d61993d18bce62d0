// libFuzzer target for the scene loader (fuzz/README.md): the bytes are a scene file's content,
// parsed and validated exactly as `fracviz SCENE.json` does (fracviz::parseSceneText, which
// loadScene uses once it has read the file), then every run's World is constructed (no stepping).
//
// Expected: the scene is accepted, or rejected with a fracviz::SceneError. A finding is anything
// else: another exception escaping, a crash, an ASan/UBSan report, a leak, a hang, or an accepted
// scene that breaks what docs/scenes.md promises about a validated scene (checked below; a broken
// promise aborts with a message, so libFuzzer keeps the input as a crash).
#include "scene/JsonReader.hpp"
#include "scene/SceneLoader.hpp"
#include "scene/WorldBuilder.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {

constexpr const char* kSource = "fuzz.json";
constexpr std::size_t kMaxWorldParticles = 1000;  // larger runs are validated, but no second World is built

[[noreturn]] void broken(const std::string& promise) {
  std::fprintf(stderr, "fuzz_scene_loader: accepted scene breaks a promise: %s\n", promise.c_str());
  std::abort();
}

void expect(bool ok, const std::string& promise) {
  if (!ok) broken(promise);
}

bool finitePositive(double x) { return std::isfinite(x) && x > 0; }

// An error message is one readable line: no control characters, valid UTF-8 (checked here on its
// own, not with the loader's helpers).
bool readableLine(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto b = static_cast<unsigned char>(text[i]);
    if (b < 0x20 || b == 0x7f) return false;
    std::size_t n = 1;
    std::uint32_t code = b;
    if (b >= 0x80) {
      if (b >= 0xF0 && b <= 0xF4) { n = 4; code = b & 0x07u; }
      else if (b >= 0xE0) { n = 3; code = b & 0x0Fu; }
      else if (b >= 0xC2 && b <= 0xDF) { n = 2; code = b & 0x1Fu; }
      else return false;
      if (i + n > text.size()) return false;
      for (std::size_t k = 1; k < n; ++k) {
        const auto c = static_cast<unsigned char>(text[i + k]);
        if ((c & 0xC0) != 0x80) return false;
        code = (code << 6) | (c & 0x3Fu);
      }
      const std::uint32_t least[] = {0, 0, 0x80, 0x800, 0x10000};
      if (code < least[n] || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return false;
    }
    i += n;
  }
  return true;
}

// FUZZ_SCENE_VERBOSE=1: print each input's verdict (for reproducing a finding by hand).
bool verbose() {
  static const bool on = std::getenv("FUZZ_SCENE_VERBOSE") != nullptr;
  return on;
}

// A name used as a directory name under the output directory: one path component, short enough
// for every file system, not a name the outputs use themselves.
void checkDirectoryName(const std::string& name, const std::string& what) {
  expect(!name.empty() && name != "." && name != "..", what + " is empty, . or ..");
  expect(name.find('/') == std::string::npos && name.find('\0') == std::string::npos, what + " holds / or NUL");
  expect(name.size() <= 255, what + " is longer than 255 bytes (NAME_MAX)");
}

void checkRun(const fracviz::RunSpec& run) {
  const std::string r = "run " + run.name + ": ";
  checkDirectoryName(run.name, r + "name");
  expect(run.name != "summary.json" && run.name != "summary.json.partial" && run.name != "figures",
         r + "name clashes with an output next to the variants' folders");
  expect(finitePositive(run.settings.timeStep), r + "time.step finite and > 0");
  expect(std::isfinite(run.duration) && run.duration >= run.settings.timeStep, r + "time.duration finite and >= step");
  expect(run.settings.gravity.allFinite(), r + "gravity finite");
  expect(run.every >= 1 && run.flushEvery >= 1, r + "output.every and flushEvery >= 1");
  expect(run.everyTime == 0 || finitePositive(run.everyTime), r + "output.everyTime finite and > 0");
  expect(!run.spheres.empty(), r + "at least one particle");
  expect(run.laws.spheres && run.laws.walls, r + "both normal laws set");
  const auto n = static_cast<Eigen::Index>(run.spheres.size());
  expect(run.initial.position.cols() == n && run.initial.velocity.cols() == n && run.initial.omega.cols() == n,
         r + "one initial state column per particle");
  expect(run.initial.position.allFinite() && run.initial.velocity.allFinite() && run.initial.omega.allFinite(),
         r + "initial state finite");
  for (const fracviz::Sphere& s : run.spheres) {
    const std::string p = r + "particle " + std::to_string(s.id) + ": ";
    expect(s.id > 0, p + "id > 0");
    expect(finitePositive(s.radius), p + "radius finite and > 0");
    expect(finitePositive(s.mass), p + "mass finite and > 0");
    expect(finitePositive(s.inertia), p + "inertia finite and > 0");
  }
  for (const fracviz::Wall& w : run.walls) {
    expect(w.point.allFinite() && w.normal.allFinite(), r + "wall finite");
    expect(std::abs(w.normal.norm() - 1.0) < 1e-9, r + "wall normal of unit length");
  }
  expect(run.resolved.is_object(), r + "resolved scene is an object");
}

void checkScene(const fracviz::SceneSpec& scene) {
  checkDirectoryName(scene.name, "scene name");
  if (scene.column) {
    const fracviz::ColumnStudySpec& c = *scene.column;
    expect(scene.runs.empty(), "a column study has no runs");
    expect(c.from >= 1 && c.from <= c.to && c.to <= 1000, "column counts in 1..1000");
    expect(finitePositive(c.setup.radius) && finitePositive(c.setup.mass) && finitePositive(c.setup.speed) &&
               finitePositive(c.setup.timeStep) && finitePositive(c.setup.maxTime),
           "column setup finite and > 0");
    expect(!c.laws.empty(), "column study has laws");
    for (const fracviz::ColumnLawSpec& law : c.laws)  // a field of calibration.csv and energy_lost.csv
      expect(!law.name.empty() && law.name.find_first_of(",\"\r\n") == std::string::npos,
             "column law name is a plain CSV field: " + law.name);
    return;
  }
  expect(!scene.runs.empty(), "a scene has at least one run");
  for (const fracviz::RunSpec& run : scene.runs) checkRun(run);

  // docs/scenes.md: each variant's scene.json is "a scene that runs on its own".
  for (const fracviz::RunSpec& run : scene.runs) {
    try {
      const fracviz::SceneSpec again = fracviz::parseSceneText(run.resolved.dump(), "scene.json");
      expect(again.runs.size() == 1 && again.runs[0].spheres.size() == run.spheres.size(),
             "run " + run.name + ": resolved scene reloads as one run with the same particles");
    } catch (const fracviz::SceneError& e) {
      broken("run " + run.name + ": resolved scene.json is rejected: " + e.what());
    }
  }

  // The engine's constructors (parseScene already builds each World once to validate it; a
  // second construction must succeed too, and is where ASan/UBSan look at the engine).
  for (const fracviz::RunSpec& run : scene.runs)
    if (run.spheres.size() <= kMaxWorldParticles) (void)fracviz::buildWorld(run);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fracviz::SceneSpec scene;
  try {
    scene = fracviz::parseSceneText(text, kSource);
  } catch (const fracviz::SceneError& e) {
    // Rejected, as it should be: the message names the source, then says what is wrong.
    const std::string_view message = e.what();
    if (verbose()) std::fprintf(stderr, "rejected: %s\n", e.what());
    const std::string prefix = std::string(kSource) + ": ";
    if (!message.starts_with(prefix) || message.size() == prefix.size())
      broken("error message does not start with the source name: " + std::string(message));
    if (!readableLine(message)) broken("error message is not one readable line: " + std::string(message));
    return 0;
  }
  checkScene(scene);
  if (verbose()) std::fprintf(stderr, "accepted: %s, %zu run(s)\n", scene.name.c_str(), scene.runs.size());
  return 0;
}
