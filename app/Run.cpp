#include "app/Run.hpp"

#include "app/ProgressBar.hpp"
#include "app/SlowRunCheck.hpp"
#include "engine/core/StateArchive.hpp"
#include "results/AtomicFile.hpp"
#include "results/BuildInfo.hpp"
#include "results/OwnFile.hpp"
#include "results/RunRecorder.hpp"
#include "results/SummaryWriter.hpp"
#include "scene/WorldBuilder.hpp"

#include <malloc.h>

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <set>
#include <stdexcept>
#include <string_view>
#include <tuple>

namespace fracviz {

namespace {
// A number in six significant digits, for messages.
std::string shortNumber(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", t);
  return text;
}

constexpr double timeSlack = 1e-9;  // as FrameSchedule: step times reach multiples of T within round-off

// The first multiple of `every` after `t`.
double nextMultiple(double t, double every) { return (std::floor(t / every + timeSlack) + 1) * every; }

// The streams a checkpoint's run continues (AtomicFile, cut back to these lengths on --restart): the
// CSV files being written in the variant's folder, just flushed by RunRecorder::save.
std::vector<RecordedFile> continuedFiles(const std::filesystem::path& outputDir, const std::string& variant) {
  std::vector<RecordedFile> files;
  constexpr std::string_view suffix = ".csv.partial";
  for (const auto& entry : std::filesystem::directory_iterator(outputDir / variant)) {
    const std::string name = entry.path().filename().string();
    if (!name.ends_with(suffix) || !std::filesystem::is_regular_file(entry.symlink_status())) continue;
    files.push_back({variant + "/" + name.substr(0, name.size() - std::string_view(".partial").size()), entry.file_size()});
  }
  return files;
}

// The collisions whose overlap passed a radius in the last step (collision.overlapBeyondRadius):
// "error" stops the variant there (exit 1); else each pair of bodies is named once, on stderr.
void reportOverlapsBeyondRadius(const RunSpec& run, Simulation& world, std::set<std::tuple<int, int, bool>>& warned,
                                ProgressBar& bar) {
  for (const OverlapBeyondRadius& o : world.takeOverlapsBeyondRadius()) {
    const std::string pair = o.withWall ? "sphere " + std::to_string(o.first) + " and wall " + std::to_string(o.second)
                                        : "spheres " + std::to_string(o.first) + " and " + std::to_string(o.second);
    const std::string what = pair + " overlap by " + shortNumber(o.overlap) + " m at t = " + shortNumber(o.time) +
                             " s, more than the radius " + shortNumber(o.radius) + " m of sphere " +
                             std::to_string(o.smaller) + ": their contact plane lies beyond its centre";
    if (run.overlapBeyondRadiusFails) throw std::runtime_error(what + " (collision.overlapBeyondRadius: error)");
    if (!warned.insert({o.first, o.second, o.withWall}).second) continue;
    bar.clear();
    std::cerr << "fracviz: warning: variant " << run.name << ": " << what
              << "; the law is too soft or the impact too fast for these spheres (summary.json counts such "
                 "collisions: collisions_beyond_radius)\n";
  }
}
}  // namespace

RunResult runScene(SceneSpec& scene, const RunOptions& options, std::ostream& report) {
  std::filesystem::create_directories(options.outputDir);
  SummaryWriter summary(options.outputDir / "summary.json", scene.name, options.version, scene.runs);
  const Checkpoint* resume = options.resume;
  if (resume) summary.restore(resume->summary);
  // Before the first step: a process killed outright leaves a summary that lists every variant
  // still to come as pending, never one that reads as complete.
  summary.write();
  ProgressBar bar(ProgressBar::wanted(options.quiet));
  const std::filesystem::path checkpointFile = options.outputDir / "checkpoint.h5";
  const bool checkpointing = options.checkpointEvery > 0 || options.checkpointOnStop;
  auto checkpoint = [&](std::size_t index, const Simulation* world, RunRecorder* recorder) {
    Checkpoint c;
    c.runId = options.folder ? options.folder->runId() : std::string();
    c.version = options.version;
    c.build = buildDescription();
    c.sceneSource = options.sceneSource;
    c.sceneText = options.sceneText;
    c.selection = options.selection;
    c.checkpointEvery = options.checkpointEvery;
    c.variantIndex = index;
    c.variant = index < scene.runs.size() ? scene.runs[index].name : std::string();
    c.summary = summary.text();
    if (world && recorder) {
      c.time = world->time();
      StateWriter engine, outputs;
      world->save(engine);
      recorder->save(outputs);
      c.engine = engine.bytes();
      c.outputs = outputs.bytes();
      c.files = continuedFiles(options.outputDir, c.variant);
    }
    writeCheckpoint(checkpointFile, c);
  };

  std::set<std::string> drawn;  // the runs whose resolved scenes the figures read after the runs
  for (const FigureSpec& figure : scene.figures) drawn.insert(figure.variants.begin(), figure.variants.end());
  double total = 0;
  for (const RunSpec& run : scene.runs) total += run.duration;
  double done = 0;
  RunResult result;

  for (std::size_t index = 0; index < scene.runs.size(); ++index) {
    RunSpec& run = scene.runs[index];
    if (resume && index < resume->variantIndex) {  // finished before the checkpoint
      done += run.duration;
      continue;
    }
    const bool continued = resume && index == resume->variantIndex && !resume->engine.empty();
    if (options.stopRequested()) {  // between two runs: the next one does not start
      result = RunResult{false, run.name, 0.0, false, checkpointing};  // the checkpoint after the run before
      summary.write();  // the runs not started stay listed as pending
      break;
    }
    const std::filesystem::path dir = options.outputDir / run.name;
    std::unique_ptr<Simulation> world;
    std::unique_ptr<RunRecorder> recorder;
    bool complete = true, untilReached = false;
    std::set<std::tuple<int, int, bool>> warnedPairs;  // named once each (reportOverlapsBeyondRadius)
    // A checkpoint of this variant is on disk: a failure keeps what it needs, so that it restarts.
    bool restartable = continued;
    try {
      if (resume && index == resume->variantIndex && !continued) {  // stopped or killed before its first checkpoint
        if (!options.folder) throw std::logic_error("runScene: a restart needs the claimed output folder");
        options.folder->clearVariant(run.name);
      }
      std::filesystem::create_directories(dir);
      // The resolved scene is written first and committed with the other files, and run.h5's copy
      // is made as text: then the document's particles, as large as the engine for a large scene,
      // are let go before the engine is built (unless a figure reads them).
      AtomicFile resolved(dir / "scene.json");
      resolved.stream() << std::setw(2) << run.resolved << '\n';  // streamed: a large scene is never one string
      std::string recordedScene = run.hdf5 && !continued ? run.resolved.dump() : std::string();
      if (!drawn.count(run.name)) {
        run.resolved.erase("particles");
        malloc_trim(0);  // the document's many small blocks, given back rather than kept for reuse
      }
      world = buildSimulation(run, options.threads);
      if (continued) {
        StateReader engine(resume->engine), outputs(resume->outputs);
        world->restore(engine);
        engine.expectEnd();
        recorder = std::make_unique<RunRecorder>(dir, run, *world, outputs);
        outputs.expectEnd();
      } else {
        recorder = std::make_unique<RunRecorder>(dir, run, *world, options.version, recordedScene);
        recordedScene = {};
      }
      world->streamCollisions(&recorder->collisions());
      world->observeCommits([&](const Simulation& w, CommitKind kind) {
        recorder->observe(w, kind);
        bar.update((done + w.time()) / total, "variant " + run.name, w.time());
      });
      if (!continued) recorder->observe(*world, CommitKind::Start);
      double nextCheckpoint =
          options.checkpointEvery > 0 ? nextMultiple(world->time(), options.checkpointEvery) : run.duration * 2 + 1;
      const double tolerance = run.settings.locateTolerance * run.settings.timeStep;  // as World::advanceTo
      SlowRunWatch slowRun(run, world->time(), options.threads);
      while (world->time() < run.duration - tolerance) {
        untilReached = world->time() >= options.until - timeSlack * std::abs(options.until);
        if (options.stopRequested() || untilReached) {
          complete = false;
          break;
        }
        world->step();
        reportOverlapsBeyondRadius(run, *world, warnedPairs, bar);
        if (const auto warning = slowRun.afterStep(world->time())) {
          bar.clear();
          std::cerr << "fracviz: warning: " << *warning << '\n';
        }
        if (world->time() >= nextCheckpoint - timeSlack * options.checkpointEvery &&
            world->time() < run.duration - tolerance) {
          checkpoint(index, world.get(), recorder.get());
          restartable = true;
          nextCheckpoint = nextMultiple(world->time(), options.checkpointEvery);
        }
      }
      if (!complete && checkpointing) {  // where it stopped, before the files are closed
        checkpoint(index, world.get(), recorder.get());
        restartable = true;
        result.checkpointed = true;
      }
      recorder->writeFinalFrame(*world);
      world->finish();
      world->observeCommits(nullptr);
      recorder->close(*world, complete);
      world->streamCollisions(nullptr);
      resolved.commit();
      summary.add(run, *world, recorder->collisions().tally(), complete);
      summary.write();
      if (complete && checkpointing && index + 1 < scene.runs.size()) checkpoint(index + 1, nullptr, nullptr);
    } catch (const std::exception& e) {
      bar.clear();
      if (world) world->observeCommits(nullptr);
      if (recorder) recorder->abandon(*world, restartable);
      if (world) world->streamCollisions(nullptr);
      const std::string when = world ? " at t = " + shortNumber(world->time()) + " s" : std::string();
      try {  // summary.json says which run failed, where and why; the runs before it stay listed
        summary.addFailed(run, world ? world->time() : 0.0, e.what());
        summary.write();
      } catch (const std::exception&) {
        // the error being reported matters more than the summary
      }
      const std::string restart =
          restartable ? "; its files up to the last checkpoint are kept: --restart " + checkpointFile.string() +
                            " continues it once the cause is fixed"
                      : std::string();
      throw std::runtime_error("variant " + run.name + " failed" + when + ": " + e.what() + restart);
    }
    done += run.duration;
    if (!options.quiet) {
      bar.clear();
      const std::size_t n = recorder->collisions().rows();
      report << run.name << ": " << n << (n == 1 ? " collision, " : " collisions, ") << world->stepCount()
             << " steps, " << world->eventCount() << " events, " << recorder->frames() << " frames"
             << (complete ? "" : " (stopped at t = " + shortNumber(world->time()) + " s)") << std::endl;
    }
    if (!complete) {
      result.complete = false;
      result.untilReached = untilReached && !options.stopRequested();
      result.variant = run.name;
      result.time = world->time();
      break;
    }
  }
  if (result.complete) {
    removeOwnFile(checkpointFile);  // every run is complete: nothing is left to restart
  }
  bar.clear();  // the per-variant lines and "results in" say the rest
  return result;
}

}  // namespace fracviz
