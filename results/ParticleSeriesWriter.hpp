#pragma once
// Per-frame CSV of the spheres themselves (output.particles) and of chosen spheres' angular
// velocity in the local frame (xi, eta, zeta) of a contact (output.localFrame), e.g. particle 1's
// in its contact with particle 5 (Fig. 7):
//   particles.csv    time,id,x,y,z,vx,vy,vz,wx,wy,wz
//   local_frame.csv  time,pair,w_xi,w_eta,w_zeta   (rows only while the pair is in collision)
#include "engine/core/StateArchive.hpp"
#include "engine/simulation/Simulation.hpp"
#include "results/AtomicFile.hpp"

#include <filesystem>
#include <memory>
#include <utility>
#include <vector>

namespace fracviz {

class ParticleSeriesWriter {
 public:
  // With `resume` (what save() wrote at a checkpoint): continue the files from there, no headers.
  ParticleSeriesWriter(const std::filesystem::path& dir, const Simulation& world, bool particles,
                       std::vector<std::pair<int, int>> localFrames, StateReader* resume = nullptr);
  void writeFrame(const Simulation& world, const std::vector<ContactView>& contacts);
  void commit();
  // Keep the .partial files if this is destroyed without commit(): a checkpoint needs them.
  void keep();
  // For a checkpoint: puts everything written on disk and saves the files' lengths.
  void save(StateWriter& out);

 private:
  std::unique_ptr<AtomicFile> particles_, local_;
  std::vector<std::pair<int, int>> localFrames_;  // sphere indices
  std::vector<int> ids_;
};

}  // namespace fracviz
