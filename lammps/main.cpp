// fracviz-lammps: LAMMPS with fracviz's styles registered (pair_style fractional, the history fix
// it creates, fix fracviz/walls), then run as `lmp` runs: the same flags (-in, -var, -log, -screen,
// ...), an input script from -in or stdin (docs/lammps.md).
#include "lammps/FixContactHistory.hpp"
#include "lammps/FixWalls.hpp"
#include "lammps/PairFractional.hpp"

#include <force.h>
#include <input.h>
#include <lammps.h>
#include <modify.h>

#include <mpi.h>

#include <cstdio>
#include <cstring>

namespace {

LAMMPS_NS::Pair* makePair(LAMMPS_NS::LAMMPS* lmp) { return new fracviz::lammps::PairFractional(lmp); }
LAMMPS_NS::Fix* makeHistory(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
  return new fracviz::lammps::FixContactHistory(lmp, narg, arg);
}
LAMMPS_NS::Fix* makeWalls(LAMMPS_NS::LAMMPS* lmp, int narg, char** arg) {
  return new fracviz::lammps::FixWalls(lmp, narg, arg);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  for (int k = 1; k < argc; ++k)
    if (rank == 0 && (std::strcmp(argv[k], "-h") == 0 || std::strcmp(argv[k], "-help") == 0))
      std::printf("fracviz-lammps: LAMMPS with fracviz's pair_style fractional and fix fracviz/walls (docs/lammps.md)\n\n");
  auto* lmp = new LAMMPS_NS::LAMMPS(argc, argv, MPI_COMM_WORLD);
  (*lmp->force->pair_map)[fracviz::lammps::PairFractional::style] = &makePair;
  (*lmp->modify->fix_map)[fracviz::lammps::FixContactHistory::style] = &makeHistory;
  (*lmp->modify->fix_map)[fracviz::lammps::FixWalls::style] = &makeWalls;
  lmp->input->file();
  delete lmp;
  MPI_Finalize();
  return 0;
}
