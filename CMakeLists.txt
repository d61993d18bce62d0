cmake_minimum_required(VERSION 3.25)
project(fracviz VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Fractional interaction law for multiparticle collisions: DEM engine, scenes, figures")
# C: no C sources, but FindHDF5 (results/) test-compiles its C component with the C compiler.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FRACVIZ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FRACVIZ_BUILD_TESTS "Build the Catch2 test suite" ON)
option(FRACVIZ_FUZZ "Build only the engine, the scene loader and the libFuzzer target fuzz/ (clang; ASan + UBSan)" OFF)

if(FRACVIZ_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FRACVIZ_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang, or the fuzz preset")
  endif()
  if(FRACVIZ_BUILD_TESTS)
    message(STATUS "FRACVIZ_FUZZ: the test suite needs results/ and app/, which a fuzz build leaves out; not building it")
    set(FRACVIZ_BUILD_TESTS OFF)
  endif()
endif()

include(cmake/ProjectOptions.cmake)   # fracviz_options: standard, warnings, sanitizers

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)

add_subdirectory(engine)    # physics: Eigen + GSL only
add_subdirectory(scene)     # JSON scenes -> engine configuration
if(FRACVIZ_FUZZ)
  add_subdirectory(fuzz)    # libFuzzer target over the scene loader: engine + scene only, no VTK/HDF5
else()
  add_subdirectory(results) # CSV / JSON result writers
  add_subdirectory(render)  # drawing off-screen (OSMesa + VTK): figures, frames
  add_subdirectory(app)     # the fracviz command line
  add_subdirectory(bench)   # benchmark helpers: the dense-scene generator; not in fuzz builds
  add_subdirectory(lammps)  # fracviz-lammps: the contact model as LAMMPS styles, where liblammps is installed
endif()

if(FRACVIZ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
