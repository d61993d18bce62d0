cmake_minimum_required(VERSION 3.25)
project(fracviz VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Fractional interaction law for multiparticle collisions: DEM engine, scenes, figures")
# C: no C sources, but FindHDF5 (results/) test-compiles its C component with the C compiler.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FRACVIZ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(FRACVIZ_BUILD_TESTS "Build the Catch2 test suite" ON)

include(cmake/ProjectOptions.cmake)   # fracviz_options: standard, warnings, sanitizers

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)

add_subdirectory(engine)    # physics: Eigen + GSL only
add_subdirectory(scene)     # JSON scenes -> engine configuration
add_subdirectory(results)   # CSV / JSON result writers
add_subdirectory(render)    # drawing off-screen (OSMesa + VTK): figures, frames
add_subdirectory(app)       # the fracviz command line

if(FRACVIZ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
