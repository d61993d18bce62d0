#pragma once
// fix fracviz/walls: sphere-wall contacts on plane walls, stepped by the same contact code as
// pair_style fractional's (engine/contact/FixedStepContact.hpp) and the packing engine's: the
// begin and end located inside the step from the sphere's drift, the law from the registry.
//
//   fix ID group fracviz/walls wall WALLID px py pz nx ny nz [wall ...] law LAW name value ...
//       [friction name value ...]
//
// A wall is the plane through (px, py, pz) with normal (nx, ny, nz) pointing into free space (it
// is normalised). Each sphere's wall contacts are slots of fix fracviz/history, so they travel
// and restart with it; their collisions go to pair_style fractional's log. It needs pair_style
// fractional, defined first.
#include "engine/contact/CollisionRecord.hpp"
#include "engine/core/Body.hpp"

#include <fix.h>

#include <vector>

namespace fracviz::lammps {

class PairFractional;

class FixWalls : public LAMMPS_NS::Fix {
 public:
  static constexpr const char* style = "fracviz/walls";

  FixWalls(LAMMPS_NS::LAMMPS* instance, int narg, char** arg);
  int setmask() override;
  void init() override;
  void setup(int vflag) override;
  void post_force(int vflag) override;

  // This rank's sphere-wall collisions in progress, as unfinished records (the log at a run's end).
  std::vector<CollisionRecord> unfinished();

 private:
  PairFractional& pair() const;

  std::vector<Wall> walls_;
  int law_ = -1;  // its index in the pair style's laws
  std::vector<int> slotOfWall_;  // post_force's: the sphere's slot of each wall, or -1
  bool admitted_ = false;
};

}  // namespace fracviz::lammps
