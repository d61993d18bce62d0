#include "results/ParticleSeriesWriter.hpp"

#include "results/CsvNumber.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace fracviz {

ParticleSeriesWriter::ParticleSeriesWriter(const std::filesystem::path& dir, const Simulation& world, bool particles,
                                           std::vector<std::pair<int, int>> localFrames, StateReader* resume) {
  for (const Sphere& s : world.spheres()) ids_.push_back(s.id);
  auto indexOf = [&](int id) {
    const auto it = std::find(ids_.begin(), ids_.end(), id);
    if (it == ids_.end()) throw std::invalid_argument("no sphere with id " + std::to_string(id));
    return static_cast<int>(it - ids_.begin());
  };
  for (const auto& [a, b] : localFrames) localFrames_.emplace_back(indexOf(a), indexOf(b));
  auto open = [&](const char* name, const char* header) {
    if (resume) return std::make_unique<AtomicFile>(dir / name, resume->getCount());
    auto file = std::make_unique<AtomicFile>(dir / name);
    file->stream() << header;
    return file;
  };
  if (particles) particles_ = open("particles.csv", "time,id,x,y,z,vx,vy,vz,wx,wy,wz\n");
  if (!localFrames_.empty()) local_ = open("local_frame.csv", "time,pair,w_xi,w_eta,w_zeta\n");
}

void ParticleSeriesWriter::writeFrame(const Simulation& world, const std::vector<ContactView>& contacts) {
  const MotionState& s = world.state();
  std::string line;
  if (particles_) {
    for (std::size_t k = 0; k < ids_.size(); ++k) {
      line.clear();
      appendNumber(line, s.t);
      line += ',' + std::to_string(ids_[k]);
      for (const Eigen::Matrix3Xd* m : {&s.position, &s.velocity, &s.omega})
        for (int axis = 0; axis < 3; ++axis) {
          line += ',';
          appendNumber(line, (*m)(axis, static_cast<Eigen::Index>(k)));
        }
      particles_->stream() << line << '\n';
    }
  }
  for (const auto& [a, b] : localFrames_) {
    for (const ContactView& c : contacts) {
      if (c.record.withWall || !((c.i == a && c.j == b) || (c.i == b && c.j == a))) continue;
      const Vec3 local = c.frame.matrix() * Vec3(s.omega.col(a));  // eq0013: w' = e . w
      line.clear();
      appendNumber(line, s.t);
      line += ',' + std::to_string(ids_[static_cast<std::size_t>(a)]) + '-' + std::to_string(ids_[static_cast<std::size_t>(b)]);
      for (int axis = 0; axis < 3; ++axis) {
        line += ',';
        appendNumber(line, local[axis]);
      }
      local_->stream() << line << '\n';
    }
  }
}

void ParticleSeriesWriter::save(StateWriter& out) {  // in the constructor's order
  if (particles_) out.putCount(particles_->flushedSize());
  if (local_) out.putCount(local_->flushedSize());
}

void ParticleSeriesWriter::commit() {
  if (particles_) particles_->commit();
  if (local_) local_->commit();
}

void ParticleSeriesWriter::keep() {
  if (particles_) particles_->keep();
  if (local_) local_->keep();
}

}  // namespace fracviz
