#include "results/RunRecorder.hpp"

namespace fracviz {

RunRecorder::RunRecorder(const std::filesystem::path& dir, const RunSpec& run, const Simulation& world,
                         const std::string& version, const std::string& scene)
    : schedule_(run.every, run.everyTime, run.eventFrames) {
  series_.emplace(dir / "timeseries.csv", world, run.trace);
  if (run.particleSeries || !run.localFrames.empty())
    particles_ = std::make_unique<ParticleSeriesWriter>(dir, world, run.particleSeries, run.localFrames);
  if (run.vtk) vtk_ = std::make_unique<VtkFrameWriter>(dir / "frames", world, run.vtkFormat);
  if (run.hdf5) hdf5_ = std::make_unique<Hdf5RunWriter>(dir / "run.h5", run, world, version, scene);
  collisions_.emplace(dir / "collisions.csv", hdf5_.get(), run.summaryCollisions);
}

namespace {
constexpr std::uint32_t recorderTag = 0x52454344;  // "RECD"
}  // namespace

RunRecorder::RunRecorder(const std::filesystem::path& dir, const RunSpec& run, const Simulation& world, StateReader& resume)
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
  collisions_.emplace(dir / "collisions.csv", hdf5_.get(), run.summaryCollisions, resume);
}

void RunRecorder::save(StateWriter& out) {
  out.putTag(recorderTag);
  schedule_.save(out);
  out.putCount(frames_);
  series_->save(out);
  if (particles_) particles_->save(out);
  if (vtk_) vtk_->save(out);
  if (hdf5_) hdf5_->save(out);
  collisions_->save(out);
}

void RunRecorder::observe(const Simulation& world, CommitKind kind) {
  if (schedule_.isFrame(world.time(), kind)) writeFrame(world);
}

void RunRecorder::writeFinalFrame(const Simulation& world) {
  if (schedule_.finalStateMissing()) writeFrame(world);
}

void RunRecorder::writeFrame(const Simulation& world) {
  const std::vector<ContactView> contacts = world.contacts();
  series_->writeFrame(world, contacts);
  if (particles_) particles_->writeFrame(world, contacts);
  if (vtk_ || hdf5_) loads_.update(world, contacts);
  if (vtk_) vtk_->writeFrame(world, loads_, contacts);
  if (hdf5_) hdf5_->writeFrame(world, loads_, contacts);
  ++frames_;
}

void RunRecorder::close(const Simulation& world, bool complete) {
  series_->commit();
  if (particles_) particles_->commit();
  if (vtk_) vtk_->close();
  if (hdf5_) hdf5_->close(world, complete);
  collisions_->close(world);
}

void RunRecorder::abandon(const Simulation& world, bool keepForCheckpoint) noexcept {
  try {
    if (vtk_) vtk_->close();
  } catch (...) {
  }
  if (keepForCheckpoint) {  // run.h5 keeps its main file and pieces when it is not closed (Hdf5RunWriter)
    series_->keep();
    if (particles_) particles_->keep();
    collisions_->keep();
    return;
  }
  try {
    if (hdf5_) hdf5_->close(world, false);
  } catch (...) {
    hdf5_->discard();
  }
}

}  // namespace fracviz
