#pragma once
// Bodies of a scene: spheres (translation + rotation) and infinite plane walls.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace fracviz {

using Vec3 = Eigen::Vector3d;

// A sphere's fixed properties. Inertia of a solid sphere: J = 2/5 m r^2.
struct Sphere {
  int id = 0;          // the scene's label (1-based in the paper's figures)
  double radius = 0;
  double mass = 0;
  double inertia = 0;
  static Sphere solid(int id, double radius, double mass) {
    return Sphere{id, radius, mass, 0.4 * mass * radius * radius};
  }
};

// An infinite plane: the side the normal points to is free space. Infinite mass and inertia.
struct Wall {
  int id = 0;
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  // unit
  double distance(const Vec3& x) const { return (x - point).dot(normal); }
};

// The integrated state of all spheres at time t, structure of arrays (column k = sphere k).
struct MotionState {
  double t = 0;
  Eigen::Matrix3Xd position;
  Eigen::Matrix3Xd velocity;
  Eigen::Matrix3Xd omega;  // angular velocity, global axes
};

// d/dt of a MotionState.
struct MotionRates {
  Eigen::Matrix3Xd velocity;      // dx/dt
  Eigen::Matrix3Xd acceleration;  // dv/dt
  Eigen::Matrix3Xd angularAcceleration;  // domega/dt
};

}  // namespace fracviz
