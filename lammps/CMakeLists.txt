# fracviz-lammps: LAMMPS with fracviz's contact model as styles (docs/lammps.md). Built where
# Debian's liblammps-dev and OpenMPI are installed (scripts/install-deps.sh), skipped elsewhere.
find_package(LAMMPS QUIET CONFIG)
find_package(MPI QUIET COMPONENTS CXX)
find_package(fmt QUIET CONFIG)
if(NOT LAMMPS_FOUND OR NOT MPI_CXX_FOUND OR NOT fmt_FOUND)
  message(STATUS "fracviz-lammps: skipped (needs liblammps-dev, libopenmpi-dev and libfmt-dev: scripts/install-deps.sh)")
  set(FRACVIZ_LAMMPS OFF PARENT_SCOPE)
  return()
endif()
set(FRACVIZ_LAMMPS ON PARENT_SCOPE)

add_executable(fracviz-lammps main.cpp PairFractional.cpp FixContactHistory.cpp FixWalls.cpp)
# compat/ first: its fmt/format.h stands in front of Debian's for the LAMMPS headers.
target_include_directories(fracviz-lammps BEFORE PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/compat)
target_include_directories(fracviz-lammps PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fracviz-lammps PRIVATE LAMMPS::lammps MPI::MPI_CXX fracviz_contact fracviz_scene fracviz_collision_csv
                                             fracviz_options)
