#include "results/RunRecorder.hpp"

namespace fracviz {

RunRecorder::RunRecorder(const std::filesystem::path& dir, const RunSpec& run, const World& world,
                         const std::string& version)
    : schedule_(run.every, run.everyTime, run.eventFrames), series_(dir / "timeseries.csv", world, run.trace) {
  if (run.particleSeries || !run.localFrames.empty())
    particles_ = std::make_unique<ParticleSeriesWriter>(dir, world, run.particleSeries, run.localFrames);
  if (run.vtk) vtk_ = std::make_unique<VtkFrameWriter>(dir / "frames", world);
  if (run.hdf5) hdf5_ = std::make_unique<Hdf5RunWriter>(dir / "run.h5", run, world, version);
}

void RunRecorder::observe(const World& world, CommitKind kind) {
  if (schedule_.isFrame(world.time(), kind)) writeFrame(world);
}

void RunRecorder::writeFinalFrame(const World& world) {
  if (schedule_.finalStateMissing()) writeFrame(world);
}

void RunRecorder::writeFrame(const World& world) {
  series_.writeFrame(world);
  if (particles_) particles_->writeFrame(world);
  if (vtk_ || hdf5_) loads_.update(world);
  if (vtk_) vtk_->writeFrame(world, loads_);
  if (hdf5_) hdf5_->writeFrame(world, loads_);
  ++frames_;
}

void RunRecorder::close(const World& world, bool complete) {
  series_.commit();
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
