#include "app/Run.hpp"

#include "app/ProgressBar.hpp"
#include "results/AtomicFile.hpp"
#include "results/CollisionLogWriter.hpp"
#include "results/RunRecorder.hpp"
#include "results/SummaryWriter.hpp"
#include "scene/WorldBuilder.hpp"

#include <cstdio>
#include <memory>
#include <stdexcept>

namespace fracviz {

namespace {
std::string seconds(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", t);
  return text;
}
}  // namespace

RunResult runScene(const SceneSpec& scene, const RunOptions& options, std::ostream& report) {
  std::filesystem::create_directories(options.outputDir);
  SummaryWriter summary(options.outputDir / "summary.json", scene.name, options.version);
  ProgressBar bar(ProgressBar::wanted(options.quiet));
  auto stopRequested = [&] { return options.stop != nullptr && *options.stop != 0; };

  double total = 0;
  for (const RunSpec& run : scene.runs) total += run.duration;
  double done = 0;
  double lastTime = 0;
  RunResult result;

  for (const RunSpec& run : scene.runs) {
    if (stopRequested()) {  // between two runs: the next one does not start
      result = RunResult{false, run.name, 0.0};
      summary.markIncomplete();
      summary.write();
      break;
    }
    const std::filesystem::path dir = options.outputDir / run.name;
    std::unique_ptr<World> world;
    std::unique_ptr<RunRecorder> recorder;
    bool complete = true;
    try {
      std::filesystem::create_directories(dir);
      world = buildWorld(run);
      recorder = std::make_unique<RunRecorder>(dir, run, *world, options.version);
      world->setObserver([&](const World& w, CommitKind kind) {
        recorder->observe(w, kind);
        bar.update((done + w.time()) / total, "variant " + run.name, w.time());
      });
      recorder->observe(*world, CommitKind::Start);
      const double tolerance = run.settings.locateTolerance * run.settings.timeStep;  // as World::advanceTo
      while (world->time() < run.duration - tolerance) {
        if (stopRequested()) {
          complete = false;
          break;
        }
        world->step();
      }
      recorder->writeFinalFrame(*world);
      world->finish();
      world->setObserver(nullptr);
      recorder->close(*world, complete);
      writeCollisionLog(dir / "collisions.csv", world->log());
      AtomicFile resolved(dir / "scene.json");
      resolved.stream() << run.resolved.dump(2) << '\n';
      resolved.commit();
      summary.add(run, *world, complete);
      summary.write();
    } catch (const std::exception& e) {
      bar.clear();
      if (world) world->setObserver(nullptr);
      if (recorder) recorder->abandon(*world);
      const std::string when = world ? " at t = " + seconds(world->time()) + " s" : std::string();
      try {  // summary.json says which run failed, where and why; the runs before it stay listed
        summary.addFailed(run, world ? world->time() : 0.0, e.what());
        summary.write();
      } catch (const std::exception&) {
        // the error being reported matters more than the summary
      }
      throw std::runtime_error("variant " + run.name + " failed" + when + ": " + e.what());
    }
    done += run.duration;
    lastTime = world->time();
    if (!options.quiet) {
      bar.clear();
      const std::size_t n = world->log().size();
      report << run.name << ": " << n << (n == 1 ? " collision, " : " collisions, ") << world->stepCount()
             << " steps, " << world->eventCount() << " events, " << recorder->frames() << " frames"
             << (complete ? "" : " (stopped at t = " + seconds(world->time()) + " s)") << std::endl;
    }
    if (!complete) {
      result = RunResult{false, run.name, world->time()};
      break;
    }
  }
  if (result.complete && !scene.runs.empty()) bar.finish("variant " + scene.runs.back().name, lastTime);
  bar.clear();
  return result;
}

}  // namespace fracviz
