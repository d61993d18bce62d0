// Times the packing engine (engine/packing/PackingWorld.hpp) on a scene: the steps alone, as LAMMPS' "Loop
// time" times its run alone. Loads SCENE.json with the scene loader (its first variant), runs
// --steps steps on --threads threads and prints one line of key=value pairs (bench/dense.sh reads it):
//   packing: spheres=N steps=S threads=T skin=M setup_seconds=X seconds=X ns_per_particle_step=X
//            pair_contacts_per_sphere=X wall_contacts=N neighbour_builds=N collisions_ended=N collision_log=on|off|streamed
//            engine_rss_mb=X kinetic_energy=X memory_exponentials=N memory_record_bytes=B thread_shares=X/X
// engine_rss_mb: the process's resident memory after the run, with the scene's JSON freed (the
// engine, its collision log, and what the C++ runtime keeps); the peak during loading is higher.
// memory_*: the sphere-sphere collisions' fixed-step fractional memory (engine/laws/fractional/FixedStepMemory.hpp),
// its kernel's exponentials and the bytes of one collision's record; 0 without one.
// thread_shares: each thread's share of the spheres in the frictionless sweep at the end
// (engine/packing/BalancedBlocks.hpp: they follow the threads' measured speed), "/"-separated.
// Usage: fracviz_packing_run SCENE.json [--steps S] [--threads T] [--skin M] [--no-log | --log-file FILE]
#include "bench/WholeNumber.hpp"
#include "engine/contact/CollisionSink.hpp"
#include "engine/laws/fractional/FixedStepMemory.hpp"
#include "engine/packing/PackingWorld.hpp"
#include "results/CollisionLogWriter.hpp"
#include "results/OwnFile.hpp"
#include "scene/SceneLoader.hpp"
#include "scene/WorldBuilder.hpp"

#include <malloc.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <cstdlib>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unistd.h>

namespace {

[[noreturn]] void usage(int code) {
  std::fputs("Usage: fracviz_packing_run SCENE.json [--steps S] [--threads T] [--skin M] [--no-log | --log-file FILE]\n"
             "Runs the scene's first variant on the packing engine (velocity Verlet, neighbour list with a skin,\n"
             "per-contact event location) for S steps (default: the scene's duration) on T threads (default:\n"
             "OpenMP's, OMP_NUM_THREADS) with skin M metres (default: the scene's engine.skin, else a tenth of\n"
             "the smallest diameter), and prints the time of the steps alone in ns per particle-step, with the\n"
             "contacts at the end.\n"
             "--no-log: count the collisions that end without recording them (no collision log; LAMMPS keeps none).\n"
             "--log-file FILE: stream the log to FILE (a new file) as collisions.csv rows, as the fracviz command\n"
             "line does, instead of holding it in memory.\n",
             code == 0 ? stdout : stderr);
  std::exit(code);
}

// The process's resident memory now, in MB (/proc/self/statm: pages), or -1.
double residentMegabytes() {
  std::ifstream statm("/proc/self/statm");
  double size = 0, resident = -1;
  if (!(statm >> size >> resident)) return -1;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

// The log streamed to a file as it ends, as fracviz streams collisions.csv (results/CollisionStream):
// rows gathered in a buffer, written every few thousand, nothing held.
class FileSink final : public fracviz::CollisionSink {
 public:
  explicit FileSink(const std::string& file)
      : file_(file), out_(fracviz::createOwnFile(file), std::ios::out) {
    rows_.assign(fracviz::collisionLogHeader);
  }
  void ended(const fracviz::CollisionRecord& record) override {
    fracviz::appendCollisionRow(rows_, record);
    if (rows_.size() >= (1u << 20)) flush();
  }
  void close() {
    flush();
    if (!out_.close()) throw std::runtime_error("cannot write " + file_ + out_.reason());
  }

 private:
  void flush() {
    out_.out().write(rows_.data(), static_cast<std::streamsize>(rows_.size()));
    rows_.clear();
  }
  std::string file_;
  fracviz::DescriptorStream out_;
  std::string rows_;
};

}  // namespace

int main(int argc, char** argv) {
  std::string scene;
  long steps = -1, threads = 0;
  double skin = 0;
  bool log = true;
  std::string logFile;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "-h" || arg == "--help") usage(0);
    if (arg == "--no-log") {
      log = false;
      continue;
    }
    const bool valued = arg == "--steps" || arg == "--threads" || arg == "--skin" || arg == "--log-file";
    if (valued && i + 1 >= argc) {
      std::fprintf(stderr, "fracviz_packing_run: %s needs a value\n", argv[i]);
      return 2;
    }
    if (arg == "--log-file") logFile = argv[++i];
    else if (arg == "--steps") steps = fracviz::bench::wholeNumber("fracviz_packing_run", arg, argv[++i]);
    else if (arg == "--threads") threads = fracviz::bench::wholeNumber("fracviz_packing_run", arg, argv[++i]);
    else if (arg == "--skin") {
      char* end = nullptr;
      skin = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(skin > 0)) {
        std::fprintf(stderr, "fracviz_packing_run: --skin: expected metres > 0, got \"%s\"\n", argv[i]);
        return 2;
      }
    } else if (arg.starts_with("-") || !scene.empty()) {
      std::fprintf(stderr, "fracviz_packing_run: unexpected argument \"%s\" (--help)\n", argv[i]);
      return 2;
    } else scene = arg;
  }
  if (scene.empty()) usage(2);
  if (!log && !logFile.empty()) {
    std::fprintf(stderr, "fracviz_packing_run: --no-log and --log-file exclude each other\n");
    return 2;
  }
  try {
    using Clock = std::chrono::steady_clock;
    const auto setupStart = Clock::now();
    fracviz::SceneSpec spec = fracviz::loadScene(scene);
    if (spec.runs.empty()) throw std::runtime_error(scene + ": no runs (a column study?)");
    fracviz::RunSpec run = std::move(spec.runs.front());
    spec = {};
    run.resolved = {};  // the scene's JSON document: not the engine's memory
    fracviz::PackingSettings settings = fracviz::packingSettings(run, static_cast<int>(threads));  // as fracviz runs it
    if (skin > 0) settings.skin = skin;
    settings.collisionLog = log;
    fracviz::PackingWorld world(run.spheres, run.walls, run.initial, run.laws, settings);
    std::optional<FileSink> sink;
    if (!logFile.empty()) {
      sink.emplace(logFile);
      world.streamCollisions(&*sink);
    }
    const long sceneSteps = std::lround(run.duration / run.settings.timeStep);
    if (steps < 0) steps = sceneSteps;
    // The fractional law's fast memory is built for collisions no older than the scene's duration.
    if (steps > sceneSteps)
      throw std::runtime_error("--steps " + std::to_string(steps) + " is more than the scene's " +
                               std::to_string(sceneSteps) + " (time.duration / time.step)");
    run = {};
    malloc_trim(0);  // return the loader's freed memory, so that the RSS after the run is the engine's
    const auto start = Clock::now();
    for (long s = 0; s < steps; ++s) world.step();
    const auto stop = Clock::now();
    if (sink) sink->close();  // the collisions still in progress stay out of it, as LAMMPS logs none
    const double seconds = std::chrono::duration<double>(stop - start).count();
    const double setup = std::chrono::duration<double>(start - setupStart).count();
    const double n = static_cast<double>(world.spheres().size());
    const std::size_t ended = world.endedCount();
    const fracviz::FixedStepMemory* memory = world.fixedStepMemory();
    std::string shares;
    for (double share : world.blocks().shares()) {
      char text[16];
      std::snprintf(text, sizeof text, "%s%.3f", shares.empty() ? "" : "/", share);
      shares += text;
    }
    std::printf("packing: spheres=%zu steps=%ld threads=%d skin=%.6g setup_seconds=%.6g seconds=%.6g "
                "ns_per_particle_step=%.6g pair_contacts_per_sphere=%.6g wall_contacts=%zu neighbour_builds=%zu "
                "collisions_ended=%zu collision_log=%s engine_rss_mb=%.1f kinetic_energy=%.17g memory_exponentials=%zu "
                "memory_record_bytes=%zu thread_shares=%s\n",
                world.spheres().size(), steps, world.threads(), world.settings().skin, setup, seconds,
                steps > 0 ? seconds * 1e9 / (n * static_cast<double>(steps)) : 0.0,
                2.0 * static_cast<double>(world.contactCount()) / n, world.wallContactCount(),
                world.neighbours().builds(), ended, !log ? "off" : sink ? "streamed" : "on", residentMegabytes(),
                world.kineticEnergy(),
                memory ? memory->exponentials() : 0, memory ? memory->recordBytes() : 0, shares.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fracviz_packing_run: %s\n", e.what());
    return 1;
  }
}
