#pragma once
// A finite quad to draw an infinite plane wall: the rectangle in the wall's plane that covers the
// projection of the box the scene occupies, so every wall frames the scene.
#include "engine/core/Body.hpp"

#include <array>
#include <vector>

namespace fracviz {

struct Box {
  Vec3 low, high;
};

// The box to frame: the spheres (centres +- radius) and the walls' points, padded on every side by
// a tenth of its diagonal (at least the largest radius).
Box frameBox(const Eigen::Matrix3Xd& positions, const std::vector<Sphere>& spheres, const std::vector<Wall>& walls);

// The quad's corners, counter-clockwise seen from the free side (the right-hand normal is the wall's).
std::array<Vec3, 4> wallQuad(const Wall& wall, const Box& box);

}  // namespace fracviz
