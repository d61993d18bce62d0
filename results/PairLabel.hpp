#pragma once
// How a contact pair is named in the outputs: `1-2` for spheres 1 and 2, `1-w1` for sphere 1 and wall 1.
#include "engine/contact/CollisionRecord.hpp"

#include <string>

namespace fracviz {

inline std::string pairLabel(int first, int second, bool withWall) {
  return std::to_string(first) + (withWall ? "-w" : "-") + std::to_string(second);
}

inline std::string pairLabel(const CollisionRecord& r) { return pairLabel(r.first, r.second, r.withWall); }

}  // namespace fracviz
