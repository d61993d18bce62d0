// fracviz: run a scene file (docs/scenes.md) and write its results. Wiring only: the command line,
// then load -> select -> run, and the mapping of errors to exit codes (0 ok, 1 runtime, 2 bad input).
#include "app/CalibrateCommand.hpp"
#include "app/ExportLammpsCommand.hpp"
#include "app/ColumnStudyRun.hpp"
#include "app/DrawFigures.hpp"
#include "app/OutputEstimate.hpp"
#include "app/OutputDirectory.hpp"
#include "app/Run.hpp"
#include "app/StopSignal.hpp"
#include "app/TimeStepCheck.hpp"
#include "engine/studies/Calibration.hpp"
#include "engine/core/StateArchive.hpp"
#include "results/BuildInfo.hpp"
#include "results/CheckpointFile.hpp"
#include "scene/JsonReader.hpp"
#include "scene/SceneLoader.hpp"
#include "scene/SelectVariants.hpp"
#include "scene/WorldBuilder.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

#ifndef FRACVIZ_VERSION
#error "FRACVIZ_VERSION must be defined by the build"
#endif

namespace {

constexpr int exitOk = 0, exitRuntime = 1, exitBadInput = 2;

const char* const footer = R"(
Writes, under DIR (default: output/<scene name>/ in the current directory):
  .fracviz-run               the folder's marker: the run id, the variants and the process
                             holding the folder (what --force and --restart check first)
  summary.json               per variant: steps, events and every collision's collisional
                             time, restitution, residual overlap, peak force, end criterion
  <variant>/timeseries.csv   time,pair,overlap,normal_velocity,normal_force,in_collision
  <variant>/collisions.csv   the collision log, one row per collision
  <variant>/scene.json       the resolved scene of the variant (runnable on its own)
  <variant>/frames/          VTK polydata per frame for ParaView: particles_NNNNNN.vtp,
                             contacts_NNNNNN.vtp, walls.vtp, particles.pvd, contacts.pvd
                             (.vtu unstructured grids instead with --vtk-format vtu)
  <variant>/run.h5           HDF5 record: frames (with the contacts in progress), particles,
                             walls, collisions, the scene
  figures/<name>.png, .csv   the figures the scene names ("figures": the paper's, and
                             energy, contacts, collision_rate for any scene), drawn
                             off-screen (no display needed) from the files above, and
                             the numbers each one shows (docs/figures.md)
  <variant>/frames/frame_NNNNNN.png   with --frames: every frame drawn (spheres coloured
                             by speed, walls, the time)
  <variant>/movie.ogv        with --movie: the run at evenly spaced times, drawn the same way
  checkpoint.h5              with --checkpoint-every or --until, while the scene is not
                             finished: the whole state, to continue with --restart
                             (removed once every variant is complete)
Each file is written as <name>.partial and renamed when complete. A scene without
"variants" runs once as the variant "base". The scene format, with the unit of every
key (SI: m, s, kg, and each law's k and c), is docs/scenes.md; the VTK and HDF5 layout,
with the unit of every field, docs/output-format.md. DIR must be new or empty, or
--force given: it clears only a folder a fracviz run wrote (its .fracviz-run marker),
and only that run's files; a folder in use by another fracviz is refused
(docs/scenes.md, "What fracviz promises about your files").

Exit codes:
  0  success
  1  runtime failure: a run failed (e.g. the state became non-finite) or a file
     could not be written; the message names the variant and the simulated time;
     also when stdout could not be written (a closed pipe, a full disk): the
     run's files are complete all the same
  2  bad input: bad command line, unreadable or invalid scene file, unknown
     --variant, DIR not empty without --force; the whole scene is checked first
     and nothing is written
  130, 143, 129  stopped by SIGINT (Ctrl-C), SIGTERM or SIGHUP: the run ends after
     its current step, every file is closed complete and valid, and run.h5 and
     summary.json say complete = false and the simulated time reached; further
     signals do not cut that short (only SIGKILL does); with --checkpoint-every, a
     checkpoint is written there too

Checkpoint and restart (docs/scenes.md):
  fracviz SCENE.json --checkpoint-every 0.01     a checkpoint every 0.01 s simulated
  fracviz SCENE.json --until 0.05                stop at t = 0.05 s with a checkpoint
  fracviz --restart DIR/checkpoint.h5            continue, from a stop or a crash; the
                             results are bit-identical to an uninterrupted run on the
                             same build)";

int fail(int code, const std::string& message) {
  std::cerr << "fracviz: " << message << '\n';
  return code;
}

// What fracviz printed must have reached stdout: a closed pipe (EPIPE, SIGPIPE being ignored) or a
// full disk (ENOSPC) turns success into a runtime failure, said on stderr. The reason is known only
// if this last flush is what failed: stdio forgets it after an earlier failed write.
int checkStdout(int code) {
  errno = 0;
  std::cout.flush();
  const int error = errno;
  if (std::cout) return code;
  std::cerr << "fracviz: cannot write to stdout"
            << (error != 0 ? std::string(": ") + std::strerror(error) : std::string(" (a closed pipe, a full disk)"))
            << "; what fracviz printed there is incomplete, the files it wrote are not affected\n";
  return code == exitOk ? exitRuntime : code;
}

}  // namespace

int main(int argc, char** argv) {
  fracviz::ignoreBrokenPipe();
  CLI::App app{"fracviz " FRACVIZ_VERSION
               ": runs the DEM scene SCENE.json (spheres, walls, a normal interaction law, optional\n"
               "variants) with the fractional-law collision engine and writes time series, collision logs\n"
               "and a summary for every variant. Dense scenes can name the packing engine (\"engine\":\n"
               "{\"type\": \"packing\"}: fixed steps, each event located per contact; --threads).",
               "fracviz"};
  std::string scenePath;
  std::string outputDir;
  std::vector<std::string> variants;
  bool listVariants = false;
  bool quiet = false;
  bool force = false;
  bool noFigures = false, drawOnly = false, frames = false, movie = false, largeOutput = false;
  int moviePictures = 0;
  std::string frameSize = "1280x720";
  std::string vtkFormat;
  double checkpointEvery = 0, until = 0;
  int threads = 0;
  std::string restartFile;
  app.add_option("SCENE.json", scenePath, "the scene file (a run scene, or a column study: docs/scenes.md)");
  CLI::Option* outputOption =
      app.add_option("-o,--output", outputDir, "output directory (default: output/<scene name>)")->type_name("DIR");
  app.add_option("--variant", variants, "run only this variant; repeat for several (default: all)")
      ->type_name("NAME")
      ->expected(1)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  app.add_flag("--list-variants", listVariants, "print the scene's variants and exit");
  app.add_flag("-q,--quiet", quiet, "no progress bar and no per-variant lines");
  app.add_flag("--force", force,
               "replace the results of the fracviz run in a non-empty output directory (only its own files: anything "
               "else there is refused)");
  app.add_flag("--large-output", largeOutput,
               "write the outputs even when they are estimated above 20 GB or the free disk space");
  app.add_flag("--no-figures", noFigures, "run without drawing the scene's figures");
  app.add_flag("--draw-only", drawOnly,
               "run nothing: draw the figures (and --frames, --movie) from the results already in DIR");
  app.add_flag("--frames", frames, "also draw every VTK frame of every variant to <variant>/frames/frame_NNNNNN.png");
  app.add_flag("--movie", movie,
               "also write each variant's <variant>/movie.ogv (Ogg Theora, 25 pictures per second): the run at evenly "
               "spaced simulated times, each the VTK frame nearest in time");
  CLI::Option* moviePicturesOption =
      app.add_option("--movie-frames", moviePictures,
                     "pictures in each --movie (default: one per VTK frame, at most 200)")
          ->type_name("N");
  app.add_option("--frame-size", frameSize, "size of the --frames and --movie pictures (default 1280x720)")
      ->type_name("WxH");
  CLI::Option* vtkFormatOption =
      app.add_option("--vtk-format", vtkFormat,
                     "the VTK frames as polydata (vtp, the default) or unstructured grids (vtu), for every variant; "
                     "overrides the scene's output.vtkFormat")
          ->type_name("vtp|vtu");
  CLI::Option* threadsOption =
      app.add_option("--threads", threads,
                     "threads of the packing engine (scenes with \"engine\": {\"type\": \"packing\"}); default: "
                     "OMP_NUM_THREADS, else every core. The results do not depend on it. The event engine has one")
          ->type_name("N");
  CLI::Option* checkpointOption =
      app.add_option("--checkpoint-every", checkpointEvery,
                     "write DIR/checkpoint.h5 every T seconds of simulated time, after each variant, and where the run "
                     "is stopped; continue with --restart")
          ->type_name("T");
  CLI::Option* untilOption =
      app.add_option("--until", until,
                     "stop at the first step at or after simulated time T (in the variant being run), as after "
                     "Ctrl-C, with a checkpoint: continue with --restart DIR/checkpoint.h5")
          ->type_name("T");
  CLI::Option* restartOption =
      app.add_option("--restart", restartFile,
                     "continue the run that wrote this checkpoint, in its folder, from where it stood: the result is "
                     "bit-identical to an uninterrupted run (same build); its scene, variants and checkpoint interval "
                     "come from the file")
          ->type_name("CHECKPOINT.h5");
  app.set_version_flag("--version", "fracviz " FRACVIZ_VERSION, "print the version and exit");
  app.footer(footer);
  fracviz::CalibrateOptions calibration;
  CLI::App* calibrate = fracviz::addCalibrateCommand(app, calibration);
  fracviz::ExportLammpsOptions exportLammps;
  CLI::App* exportCommand = fracviz::addExportLammpsCommand(app, exportLammps);
  app.require_subcommand(0, 1);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return fail(exitBadInput, std::string(e.what()) + " (see fracviz --help)");
  }
  if (calibrate->parsed()) {
    try {
      fracviz::runCalibrate(calibration, std::cout);
      return checkStdout(exitOk);
    } catch (const fracviz::CalibrationError& e) {
      return fail(exitBadInput, std::string("calibrate: ") + e.what());
    } catch (const std::exception& e) {
      return fail(exitRuntime, std::string("calibrate: ") + e.what());
    }
  }
  if (exportCommand->parsed()) {
    try {
      fracviz::runExportLammps(exportLammps);
      return exitOk;
    } catch (const fracviz::SceneError& e) {
      return fail(exitBadInput, std::string("export-lammps: ") + e.what());
    } catch (const std::invalid_argument& e) {
      return fail(exitBadInput, std::string("export-lammps: ") + e.what());
    } catch (const std::exception& e) {
      return fail(exitRuntime, std::string("export-lammps: ") + e.what());
    }
  }
  if (checkpointOption->count() > 0 && !(checkpointEvery > 0 && std::isfinite(checkpointEvery)))
    return fail(exitBadInput, "--checkpoint-every: must be a time > 0 in seconds, got " + checkpointOption->as<std::string>());
  if (untilOption->count() > 0 && !(until > 0 && std::isfinite(until)))
    return fail(exitBadInput, "--until: must be a time > 0 in seconds, got " + untilOption->as<std::string>());
  if (outputOption->count() > 0 && outputDir.empty())
    return fail(exitBadInput, "--output: an empty folder name (leave out -o for the default output/<scene name>)");
  if (outputOption->count() > 0 && outputDir.front() == '-')
    return fail(exitBadInput, "--output: expected a folder, got the option-like '" + outputDir +
                                  "' (for a folder of that name write ./" + outputDir + ")");
  if (vtkFormatOption->count() > 0 && vtkFormat != "vtp" && vtkFormat != "vtu")
    return fail(exitBadInput, "--vtk-format: must be vtp or vtu, got '" + vtkFormat + "'");
  if (moviePicturesOption->count() > 0 && !(moviePictures >= 1 && moviePictures <= 1000000))
    return fail(exitBadInput, "--movie-frames: must be an integer from 1 to 1000000, got " +
                                  moviePicturesOption->as<std::string>());
  if (moviePicturesOption->count() > 0 && !movie) return fail(exitBadInput, "--movie-frames: without --movie there is no movie");
  if (threadsOption->count() > 0 && !(threads >= 1 && threads <= 1024))
    return fail(exitBadInput, "--threads: must be an integer from 1 to 1024, got " + threadsOption->as<std::string>());

  fracviz::SceneSpec scene;
  std::string sceneText;
  fracviz::Checkpoint checkpoint;
  const bool restarting = restartOption->count() > 0;
  if (restarting) {
    for (const auto& [given, name] : {std::pair{!scenePath.empty(), "SCENE.json"}, std::pair{!outputDir.empty(), "--output"},
                                      std::pair{!variants.empty(), "--variant"}, std::pair{force, "--force"},
                                      std::pair{drawOnly, "--draw-only"}, std::pair{listVariants, "--list-variants"},
                                      std::pair{vtkFormatOption->count() > 0, "--vtk-format"}})
      if (given)
        return fail(exitBadInput, std::string("--restart takes the scene, the variants and the output folder from the "
                                              "checkpoint: leave out ") + name);
    try {
      checkpoint = fracviz::readCheckpoint(restartFile);
    } catch (const std::exception& e) {
      return fail(exitBadInput, e.what());
    }
    const std::string build = fracviz::buildDescription();
    if (checkpoint.version != FRACVIZ_VERSION || checkpoint.build != build)
      return fail(exitBadInput, "cannot restart from " + restartFile + ": it was written by fracviz " + checkpoint.version +
                                    " (" + checkpoint.build + "), this is fracviz " FRACVIZ_VERSION " (" + build +
                                    "); a bit-identical continuation needs the same build");
    scenePath = checkpoint.sceneSource;
    sceneText = checkpoint.sceneText;
    variants = checkpoint.selection;
    outputDir = std::filesystem::path(restartFile).parent_path().string();
    if (outputDir.empty()) outputDir = ".";
    if (checkpointOption->count() == 0) checkpointEvery = checkpoint.checkpointEvery;
  }
  if (scenePath.empty()) return fail(exitBadInput, "SCENE.json is required (see fracviz --help)");

  try {
    if (!restarting) sceneText = fracviz::readSceneText(scenePath);
    scene = fracviz::parseSceneText(sceneText, scenePath);
    if (scene.column && (!variants.empty() || listVariants))
      throw fracviz::SceneError(scenePath + ": a column study has no variants (its laws and np are all run)");
    scene = fracviz::selectVariants(std::move(scene), variants);
    if (vtkFormatOption->count() > 0)
      for (fracviz::RunSpec& run : scene.runs)
        run.vtkFormat = vtkFormat == "vtu" ? fracviz::VtkFormat::UnstructuredGrid : fracviz::VtkFormat::PolyData;
  } catch (const fracviz::SceneError& e) {
    return fail(exitBadInput, (restarting ? "the scene of " + restartFile + ": " : std::string()) + e.what());
  }
  if (scene.column && (checkpointOption->count() > 0 || untilOption->count() > 0))
    return fail(exitBadInput, std::string(checkpointOption->count() > 0 ? "--checkpoint-every" : "--until") +
                                  ": a column study is not checkpointed (its runs are short: run it again)");
  if (restarting && (checkpoint.variantIndex >= scene.runs.size() || scene.runs[checkpoint.variantIndex].name != checkpoint.variant))
    return fail(exitBadInput, "cannot restart from " + restartFile + ": its variant '" + checkpoint.variant +
                                  "' is not run " + std::to_string(checkpoint.variantIndex + 1) + " of its scene");
  if (restarting && !checkpoint.engine.empty()) {  // before any file is touched: does the state fit its scene?
    try {
      auto world = fracviz::buildSimulation(scene.runs[checkpoint.variantIndex], threads);
      fracviz::StateReader state(checkpoint.engine);
      world->restore(state);
      state.expectEnd();
    } catch (const std::exception& e) {
      return fail(exitBadInput, "cannot restart from " + restartFile + ": " + e.what());
    }
  }

  if (listVariants) {
    std::size_t width = 0;
    for (const auto& run : scene.runs) width = std::max(width, run.name.size());
    for (const auto& run : scene.runs)
      std::cout << std::left << std::setw(static_cast<int>(width)) << run.name << "  " << run.description << '\n';
    return checkStdout(exitOk);
  }

  fracviz::DrawOptions draw;
  {
    int w = 0, h = 0;
    char x = 0, rest = 0;
    std::istringstream size(frameSize);
    if (!(size >> w >> x >> h) || x != 'x' || size >> rest || w < 16 || h < 16 || w > 8192 || h > 8192)
      return fail(exitBadInput, "--frame-size: expected WIDTHxHEIGHT in pixels, 16..8192 each, got '" + frameSize + "'");
    draw.frameWidth = w;
    draw.frameHeight = h;
  }
  if (noFigures && drawOnly && !frames && !movie)
    return fail(exitBadInput, "--draw-only with --no-figures draws nothing (add --frames or --movie for those only)");
  if (frames && scene.column) return fail(exitBadInput, "--frames: a column study writes no VTK frames");
  if (movie && scene.column) return fail(exitBadInput, "--movie: a column study writes no VTK frames");
  draw.frames = frames;
  draw.movie = movie;
  draw.moviePictures = static_cast<std::size_t>(moviePictures);
  draw.quiet = quiet;

  fracviz::RunOptions options;
  options.outputDir = outputDir.empty() ? std::filesystem::path("output") / scene.name : std::filesystem::path(outputDir);
  options.quiet = quiet;
  options.threads = threads;
  options.version = FRACVIZ_VERSION;
  options.checkpointEvery = checkpointEvery;
  options.checkpointOnStop = checkpointEvery > 0 || untilOption->count() > 0;
  if (untilOption->count() > 0) options.until = until;
  options.sceneSource = scenePath;
  options.sceneText = std::move(sceneText);  // a large scene's text: held once
  options.selection = variants;
  if (restarting) options.resume = &checkpoint;
  draw.outputDir = options.outputDir;
  std::optional<fracviz::RunFolder> folder;  // claimed and locked from here until fracviz exits
  if (drawOnly) {
    std::error_code ec;
    if (!std::filesystem::is_directory(options.outputDir, ec))
      return fail(exitBadInput, "--draw-only: " + options.outputDir.string() + " holds no results (run the scene first)");
    try {
      folder = fracviz::lockResultsDirectory(options.outputDir);
    } catch (const fracviz::OutputDirectoryError& e) {
      return fail(e.badInput() ? exitBadInput : exitRuntime, std::string("--draw-only: ") + e.what());
    }
    try {
      if (!noFigures) fracviz::drawFigures(scene, draw, std::cout);
      if (draw.frames) fracviz::drawFrameSequences(scene, draw, std::cout);
      if (draw.movie) fracviz::drawMovies(scene, draw, std::cout);
    } catch (const std::exception& e) {
      return fail(exitRuntime, e.what());
    }
    return checkStdout(exitOk);
  }
  // A restart continues a run that passed these checks when it started, in the folder it wrote.
  if (!restarting)
    for (const std::string& warning : fracviz::timeStepWarnings(scene)) std::cerr << "fracviz: warning: " << warning << '\n';
  if (!restarting && !scene.column && !largeOutput) {  // before anything is written (docs/scenes.md, "Large outputs")
    const fracviz::OutputEstimate estimate = fracviz::estimateOutput(scene, checkpointEvery > 0 || until > 0);
    const double limit = fracviz::outputLimit(options.outputDir);
    const std::string rebuilt = estimate.rebuilt > 0 ? "; with checkpoints a run.h5 is held twice while it is built: " +
                                                           fracviz::bytesText(estimate.rebuilt) + " more"
                                                     : "";
    if (estimate.bytes > limit)
      return fail(exitBadInput, scenePath + ": the outputs would take about " + fracviz::bytesText(estimate.bytes) +
                                    " (" + estimate.largest + rebuilt + "), more than the " + fracviz::bytesText(limit) +
                                    " allowed here (20 GB, or the free space if less); raise output.every or "
                                    "output.everyTime, switch off output.vtk / output.hdf5, or pass --large-output");
  }
  try {
    if (restarting) {
      folder = fracviz::reopenOutputDirectory(options.outputDir, checkpoint, FRACVIZ_VERSION);
    } else {
      std::vector<std::string> names;
      for (const fracviz::RunSpec& run : scene.runs) names.push_back(run.name);
      folder = fracviz::prepareOutputDirectory(options.outputDir, force, scenePath, names, FRACVIZ_VERSION);
    }
  } catch (const fracviz::OutputDirectoryError& e) {
    const std::string context = restarting ? "cannot restart from " + restartFile + ": " : std::string();
    return fail(e.badInput() ? exitBadInput : exitRuntime, context + e.what());
  }
  options.folder = &*folder;
  fracviz::installStopHandlers();
  options.stop = &fracviz::stopSignal;
  fracviz::RunResult result;
  try {
    result = scene.column ? fracviz::runColumnStudy(scene.name, *scene.column, options, std::cout)
                          : fracviz::runScene(scene, options, std::cout);
  } catch (const std::exception& e) {
    return fail(exitRuntime, e.what());
  }
  if (result.complete) {
    try {
      if (!noFigures) fracviz::drawFigures(scene, draw, std::cout);
      if (draw.frames) fracviz::drawFrameSequences(scene, draw, std::cout);
      if (draw.movie) fracviz::drawMovies(scene, draw, std::cout);
    } catch (const std::exception& e) {
      return fail(exitRuntime, e.what());
    }
  }
  if (!quiet) std::cout << "results in " << options.outputDir.string() << '\n';
  const std::string continuation =
      result.checkpointed ? "; continue with: fracviz --restart " + (options.outputDir / "checkpoint.h5").string() : "";
  if (!result.complete && result.untilReached) {
    if (!quiet)
      std::cout << "stopped at t = " << result.time << " s in variant " << result.variant << " (--until)" << continuation
                << '\n';
    return checkStdout(exitOk);
  }
  if (!result.complete) {
    const int signal = fracviz::stopSignal;
    std::ostringstream message;
    message << "stopped by " << fracviz::signalName(signal) << ": ";
    if (scene.column)  // a column study's runs are its laws and sphere counts, not variants in time
      message << "law " << result.variant << " at np = " << result.time
              << "; energy_lost.csv holds the columns finished before it, and summary.json says complete = false";
    else
      message << "variant " << result.variant << " at t = " << result.time
              << " s; every file is complete up to there and marked complete = false" << continuation;
    return checkStdout(fail(fracviz::exitCodeFor(signal), message.str()));
  }
  return checkStdout(exitOk);
}
