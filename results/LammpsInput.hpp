#pragma once
// A run scene as LAMMPS input for fracviz-lammps (docs/lammps.md): `in.lmp`, the commands, and
// `data.lmp`, the atoms. The spheres keep their ids as atom tags and their masses exactly; the
// normal laws go to pair_style fractional and fix fracviz/walls by their registered parameters; gravity, the time step,
// the duration (the fractional memory's horizon too), the neighbour skin and the frame interval
// follow the scene. What LAMMPS's styles cannot run yet is refused by LammpsExportRefused, naming
// the scene's key.
#include "scene/Scene.hpp"

#include <stdexcept>
#include <string>

namespace fracviz {

// A bad input for the exporter (exit 2), as std::invalid_argument is.
class LammpsExportRefused : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct LammpsInput {
  std::string input;  // in.lmp
  std::string data;   // data.lmp
};

// `scene` names the scene in the files' headers. Throws LammpsExportRefused.
LammpsInput lammpsInputFor(const RunSpec& run, const std::string& scene);

}  // namespace fracviz
