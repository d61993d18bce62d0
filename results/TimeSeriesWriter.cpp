#include "results/TimeSeriesWriter.hpp"

#include "results/CsvNumber.hpp"
#include "results/PairLabel.hpp"

#include <stdexcept>

namespace fracviz {

TimeSeriesWriter::TimeSeriesWriter(const std::filesystem::path& file, const Simulation& world,
                                   const std::vector<std::pair<int, int>>& trace,
                                   StateReader* resume)
    : file_(resume ? AtomicFile(file, resume->getCount()) : AtomicFile(file)) {
  auto indexOf = [&](int id) {
    const auto& spheres = world.spheres();
    for (std::size_t k = 0; k < spheres.size(); ++k)
      if (spheres[k].id == id) return static_cast<int>(k);
    throw std::invalid_argument("TimeSeriesWriter: no sphere has id " + std::to_string(id));
  };
  for (auto [a, b] : trace) trace_.push_back(Traced{indexOf(a), indexOf(b), pairLabel(a, b, false)});
  if (!resume) file_.stream() << "time,pair,overlap,normal_velocity,normal_force,in_collision\n";
}

void TimeSeriesWriter::writeFrame(const Simulation& world, const std::vector<ContactView>& contacts) {
  const double t = world.time();
  auto sameSpheres = [](const ContactView& c, int i, int j) {
    return !c.record.withWall && ((c.i == i && c.j == j) || (c.i == j && c.j == i));
  };
  for (const Traced& p : trace_) {
    const ContactView* active = nullptr;
    for (const ContactView& c : contacts)
      if (sameSpheres(c, p.i, p.j)) active = &c;
    writeRow(t, p.label, world.pairGeometry(p.i, p.j).overlap, world.pairNormalVelocity(p.i, p.j),
             active ? active->force : 0.0, active != nullptr);
  }
  for (const ContactView& c : contacts) {
    bool traced = false;
    for (const Traced& p : trace_) traced = traced || sameSpheres(c, p.i, p.j);
    if (!traced) writeRow(t, pairLabel(c.record), c.geometry.overlap, c.normalVelocity, c.force, true);
  }
}

void TimeSeriesWriter::writeRow(double t, const std::string& label, double overlap, double velocity, double force,
                                bool inCollision) {
  line_.clear();
  appendNumber(line_, t);
  line_ += ',';
  line_ += label;
  line_ += ',';
  appendNumber(line_, overlap);
  line_ += ',';
  appendNumber(line_, velocity);
  line_ += ',';
  appendNumber(line_, force);
  line_ += inCollision ? ",1\n" : ",0\n";
  file_.stream() << line_;
}

}  // namespace fracviz
