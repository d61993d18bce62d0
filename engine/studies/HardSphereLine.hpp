#pragma once
// Event-driven hard spheres on a line (1D), for the comparison of Fig. 5: instantaneous binary
// collisions with a restitution coefficient, predicted in a priority queue, above an optional
// bottom wall. No forces act between collisions.
//
// Inelastic collapse (infinitely many collisions in finite time, e.g. a dense column on a plate)
// is survived by making collisions elastic when they are too soft or too frequent:
//  - elasticBelow: relative normal speed below which e = 1 (a velocity-dependent restitution);
//  - contactDuration: the TC model of Luding and McNamara (1998): e = 1 if either body collided
//    less than this time ago.
// Either may be zero (off). docs/physics.md says which the column uses and why.
#include <cstddef>
#include <functional>
#include <optional>
#include <queue>
#include <vector>

namespace fracviz {

struct HardSphereLineSettings {
  double restitution = 1.0;      // sphere-sphere
  double wallRestitution = 1.0;  // sphere-wall
  double elasticBelow = 0.0;     // [m/s]
  double contactDuration = 0.0;  // [s]
  std::size_t maxCollisions = 100'000'000;
};

class HardSphereLine {
 public:
  // Spheres ordered along the line (position[i] + radius[i] <= position[i+1] - radius[i+1]);
  // `wall`: the position of a bottom wall below sphere 0, if any.
  HardSphereLine(std::vector<double> radius, std::vector<double> mass, std::vector<double> position,
                 std::vector<double> velocity, std::optional<double> wall, HardSphereLineSettings settings);

  // Processes collisions, in time order, until none is predicted any more (every pair and the wall
  // contact separating), the collision limit is reached or `stop` (asked every few thousand
  // collisions; may be empty) says so. Returns true if none is predicted.
  bool run(const std::function<bool()>& stop = {});

  double time() const { return now_; }
  std::size_t collisions() const { return collisions_; }
  std::size_t elasticCollisions() const { return elastic_; }  // made elastic by either rule
  double velocity(std::size_t i) const { return velocity_[i]; }
  double position(std::size_t i) const;  // at time()
  double kineticEnergy() const;

 private:
  struct Event {
    double time;
    int first;  // -1: the wall, with sphere `second` = 0
    int second;
    unsigned stampFirst, stampSecond;
    bool operator>(const Event& o) const {
      return time > o.time || (time == o.time && (first > o.first || (first == o.first && second > o.second)));
    }
  };
  double positionAt(std::size_t i, double t) const { return position_[i] + velocity_[i] * (t - since_[i]); }
  void predict(std::size_t i);  // the events of sphere i with its neighbours and the wall
  void predictPair(std::size_t i);  // spheres i and i + 1
  void moveTo(std::size_t i, double t);
  bool soft(double speed, double t, int a, int b) const;

  std::vector<double> radius_, mass_, position_, velocity_, since_, lastCollision_;
  std::vector<unsigned> stamp_;
  std::optional<double> wall_;
  HardSphereLineSettings settings_;
  std::priority_queue<Event, std::vector<Event>, std::greater<Event>> queue_;
  double now_ = 0;
  std::size_t collisions_ = 0, elastic_ = 0;
};

}  // namespace fracviz
