#include "app/Run.hpp"

#include "app/ProgressBar.hpp"
#include "results/AtomicFile.hpp"
#include "results/CollisionLogWriter.hpp"
#include "results/SummaryWriter.hpp"
#include "results/TimeSeriesWriter.hpp"
#include "scene/WorldBuilder.hpp"

#include <cstdio>
#include <stdexcept>

namespace fracviz {

namespace {
std::string seconds(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", t);
  return text;
}
}  // namespace

void runScene(const SceneSpec& scene, const RunOptions& options, std::ostream& report) {
  std::filesystem::create_directories(options.outputDir);
  SummaryWriter summary(options.outputDir / "summary.json", scene.name, options.version);
  ProgressBar bar(ProgressBar::wanted(options.quiet));

  double total = 0;
  for (const RunSpec& run : scene.runs) total += run.duration;
  double done = 0;
  double lastTime = 0;

  for (const RunSpec& run : scene.runs) {
    const std::filesystem::path dir = options.outputDir / run.name;
    std::unique_ptr<World> world;
    try {
      std::filesystem::create_directories(dir);
      world = buildWorld(run);
      TimeSeriesWriter series(dir / "timeseries.csv", *world, run.trace, run.every);
      world->setObserver([&](const World& w, CommitKind kind) {
        series.observe(w, kind);
        bar.update((done + w.time()) / total, run.name, w.time());
      });
      series.observe(*world, CommitKind::Start);
      world->advanceTo(run.duration);
      world->finish();
      world->setObserver(nullptr);
      series.commit();
      writeCollisionLog(dir / "collisions.csv", world->log());
      AtomicFile resolved(dir / "scene.json");
      resolved.stream() << run.resolved.dump(2) << '\n';
      resolved.commit();
      summary.add(run, *world);
      summary.write();
    } catch (const std::exception& e) {
      bar.clear();
      const std::string when = world ? " at t = " + seconds(world->time()) + " s" : std::string();
      throw std::runtime_error("variant " + run.name + " failed" + when + ": " + e.what());
    }
    done += run.duration;
    lastTime = world->time();
    if (!options.quiet) {
      bar.clear();
      const std::size_t n = world->log().size();
      report << run.name << ": " << n << (n == 1 ? " collision, " : " collisions, ") << world->stepCount()
             << " steps, " << world->eventCount() << " events" << std::endl;
    }
  }
  if (!scene.runs.empty()) bar.finish(scene.runs.back().name, lastTime);
}

}  // namespace fracviz
