#include "results/RunRecorder.hpp"

namespace fracviz {

RunRecorder::RunRecorder(const std::filesystem::path& dir, const RunSpec& run, const World& world,
                         const std::string& version)
    : schedule_(run.every, run.everyTime, run.eventFrames) {
  series_.emplace(dir / "timeseries.csv", world, run.trace);
  if (run.particleSeries || !run.localFrames.empty())
    particles_ = std::make_unique<ParticleSeriesWriter>(dir, world, run.particleSeries, run.localFrames);
  if (run.vtk) vtk_ = std::make_unique<VtkFrameWriter>(dir / "frames", world);
  if (run.hdf5) hdf5_ = std::make_unique<Hdf5RunWriter>(dir / "run.h5", run, world, version);
}

namespace {
constexpr std::uint32_t recorderTag = 0x52454344;  // "RECD"
}  // namespace

RunRecorder::RunRecorder(const std::filesystem::path& dir, const RunSpec& run, const World& world, StateReader& resume)
    : schedule_(run.every, run.everyTime, run.eventFrames) {
  resume.expectTag(recorderTag, "the output files' positions");
  schedule_.restore(resume);
  frames_ = resume.getCount();
  // In the order save() wrote them, which is the order the files are listed in the scene's output.
  series_.emplace(dir / "timeseries.csv", world, run.trace, &resume);
  if (run.particleSeries || !run.localFrames.empty())
    particles_ = std::make_unique<ParticleSeriesWriter>(dir, world, run.particleSeries, run.localFrames, &resume);
  if (run.vtk) vtk_ = std::make_unique<VtkFrameWriter>(dir / "frames", world, resume);
  if (run.hdf5) hdf5_ = std::make_unique<Hdf5RunWriter>(dir / "run.h5", run, resume);
}

void RunRecorder::save(StateWriter& out) {
  out.putTag(recorderTag);
  schedule_.save(out);
  out.putCount(frames_);
  series_->save(out);
  if (particles_) particles_->save(out);
  if (vtk_) vtk_->save(out);
  if (hdf5_) hdf5_->save(out);
}

void RunRecorder::observe(const World& world, CommitKind kind) {
  if (schedule_.isFrame(world.time(), kind)) writeFrame(world);
}

void RunRecorder::writeFinalFrame(const World& world) {
  if (schedule_.finalStateMissing()) writeFrame(world);
}

void RunRecorder::writeFrame(const World& world) {
  series_->writeFrame(world);
  if (particles_) particles_->writeFrame(world);
  if (vtk_ || hdf5_) loads_.update(world);
  if (vtk_) vtk_->writeFrame(world, loads_);
  if (hdf5_) hdf5_->writeFrame(world, loads_);
  ++frames_;
}

void RunRecorder::close(const World& world, bool complete) {
  series_->commit();
  if (particles_) particles_->commit();
  if (vtk_) vtk_->close();
  if (hdf5_) hdf5_->close(world, complete);
}

void RunRecorder::abandon(const World& world) noexcept {
  try {
    if (vtk_) vtk_->close();
  } catch (...) {
  }
  try {
    if (hdf5_) hdf5_->close(world, false);
  } catch (...) {
  }
}

}  // namespace fracviz
