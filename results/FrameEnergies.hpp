#pragma once
// The energies of a run at its frames, read back from its run.h5 (docs/output-format.md): what the
// standard `energy` figure draws. HDF5 stays in the implementation.
#include "engine/core/Body.hpp"

#include <filesystem>
#include <vector>

namespace fracviz {

struct FrameEnergies {
  std::vector<double> time;           // s, /frames/time
  std::vector<double> translational;  // J, /frames/kinetic_energy_translational
  std::vector<double> rotational;     // J, /frames/kinetic_energy_rotational
  // J: the gravitational potential energy against frame 0's, -sum m g . (x - x0), from
  // /frames/position and /particles/mass (zero without gravity).
  std::vector<double> potential;
};

// Reads `runH5` (a complete run.h5, or one a stopped run completed). Throws std::runtime_error
// naming the file and the dataset that is missing or unreadable.
FrameEnergies readFrameEnergies(const std::filesystem::path& runH5, const Vec3& gravity);

}  // namespace fracviz
