#pragma once
// The VTK XML polydata of a run (docs/output-format.md), under the variant's frames/ folder:
//   particles_NNNNNN.vtp  one point and one vertex cell per sphere; point arrays id, radius, mass,
//                         velocity, omega, force, torque, active_contacts; field data time
//   contacts_NNNNNN.vtp   one line cell per collision in progress, centre to centre (a wall: centre
//                         to the contact point); cell arrays normal_force, tangential_force,
//                         friction_state, overlap, collision_id; field data time
//   walls.vtp             each wall as a quad framing the scene (written once)
//   particles.pvd, contacts.pvd  the collections with every frame's physical time
// Written by vtkXMLPolyDataWriter (binary appended, zlib), each file as `<name>.partial` renamed
// when complete. In VtkFormat::UnstructuredGrid the same files are .vtu, written by
// vtkXMLUnstructuredGridWriter: the same points and arrays, the cells as VTK_VERTEX, VTK_LINE and
// VTK_QUAD. The VTK objects live in the implementation: this header needs no VTK.
// Constructing one raises glibc's heap trim threshold (process-wide; see the constructor: VTK's
// zlib compression would otherwise cost a page-fault storm per file).
#include "engine/core/StateArchive.hpp"
#include "engine/simulation/Simulation.hpp"
#include "results/ParticleLoads.hpp"
#include "scene/Scene.hpp"

#include <cstddef>
#include <filesystem>
#include <memory>

namespace fracviz {

class VtkFrameWriter {
 public:
  // Creates `framesDir` and writes walls.vtp and empty collections. Throws std::runtime_error.
  VtkFrameWriter(const std::filesystem::path& framesDir, const Simulation& world, VtkFormat format);
  // Continues the frames of a checkpoint (`resume`: what save() wrote, its format included):
  // walls.vtp stays as it is, frame files past the checkpoint's last frame are removed. Throws
  // std::runtime_error.
  VtkFrameWriter(const std::filesystem::path& framesDir, const Simulation& world, StateReader& resume);
  VtkFrameWriter(const VtkFrameWriter&) = delete;
  VtkFrameWriter& operator=(const VtkFrameWriter&) = delete;
  ~VtkFrameWriter();

  // The world's committed state as the next frame; `loads` are that state's (ParticleLoads::update).
  void writeFrame(const Simulation& world, const ParticleLoads& loads, const std::vector<ContactView>& contacts);

  // Rewrites the collections with every frame written (they are also rewritten as the stream
  // grows, each time its length doubles). Throws std::runtime_error.
  void close();

  std::size_t frames() const;

  // For a checkpoint: the frames' times (every frame file is complete once written).
  void save(StateWriter& out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fracviz
