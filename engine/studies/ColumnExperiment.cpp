#include "engine/studies/ColumnExperiment.hpp"

#include "engine/studies/HardSphereLine.hpp"
#include "engine/world/World.hpp"

#include <algorithm>
#include <stdexcept>

namespace fracviz {
namespace {
double positionOf(const ColumnSetup& s, int i) { return s.radius * (1 + 2 * i); }  // touching, from the plate z = 0

bool approaching(const World& w) {
  const Eigen::Matrix3Xd& v = w.state().velocity;
  if (v(2, 0) < 0) return true;  // towards the plate
  for (Eigen::Index i = 0; i + 1 < v.cols(); ++i)
    if (v(2, i) > v(2, i + 1)) return true;
  return false;
}
}  // namespace

ColumnOutcome runColumn(const ColumnSetup& s, std::shared_ptr<const NormalLaw> spheres,
                        std::shared_ptr<const NormalLaw> plate, const StopRequest& stop) {
  if (s.count < 1) throw std::invalid_argument("column: the number of spheres must be >= 1");
  std::vector<Sphere> bodies;
  MotionState state;
  state.position.setZero(3, s.count);
  state.velocity.setZero(3, s.count);
  state.omega.setZero(3, s.count);
  for (int i = 0; i < s.count; ++i) {
    bodies.push_back(Sphere::solid(i + 1, s.radius, s.mass));
    state.position(2, i) = positionOf(s, i);
    state.velocity(2, i) = -s.speed;
  }
  WorldSettings settings;
  settings.timeStep = s.timeStep;
  World world(std::move(bodies), {Wall{}}, std::move(state), Interactions{std::move(spheres), std::move(plate)},
              settings);
  const double initial = world.kineticEnergy();
  ColumnOutcome out;
  world.setObserver([&](const World& w, CommitKind) {
    int cluster = 0;
    for (const ActiveCollision& c : w.active()) cluster = std::max(cluster, c.record.clusterSize);
    out.largestCluster = std::max(out.largestCluster, cluster);
  });
  while (world.time() < s.maxTime) {
    if (stop && stop()) {
      out.stopped = true;
      break;
    }
    world.step();
    if (world.active().empty() && !approaching(world)) {
      out.settled = true;
      break;
    }
  }
  out.settleTime = world.time();
  out.collisions = world.log().size() + world.active().size();
  out.energyLost = 1 - world.kineticEnergy() / initial;  // eq48 (no rotation in the column)
  return out;
}

ColumnOutcome runColumnEventDriven(const ColumnSetup& s, double restitution, double plateRestitution,
                                   double elasticBelow, const StopRequest& stop) {
  std::vector<double> radius(s.count, s.radius), mass(s.count, s.mass), position(s.count), velocity(s.count, -s.speed);
  for (int i = 0; i < s.count; ++i) position[i] = positionOf(s, i);
  HardSphereLineSettings settings;
  settings.restitution = restitution;
  settings.wallRestitution = plateRestitution;
  settings.elasticBelow = elasticBelow;
  HardSphereLine line(radius, mass, position, velocity, 0.0, settings);
  const double initial = line.kineticEnergy();
  ColumnOutcome out;
  out.settled = line.run(stop);
  out.stopped = !out.settled && stop && stop();
  out.settleTime = line.time();
  out.collisions = line.collisions();
  out.energyLost = 1 - line.kineticEnergy() / initial;
  return out;
}

}  // namespace fracviz
