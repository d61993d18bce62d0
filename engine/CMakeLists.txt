# The physics: Eigen + GSL (+ OpenMP in the packing engine) only. No file formats, no rendering, no JSON.
# One library per folder; each links only the folders below it, so the direction of the dependencies
# is the one docs/architecture.md draws:
#   core <- laws, friction, events <- contact <- simulation <- world, packing <- studies
# fracviz_engine is all of them, for the code outside engine/.

# No a * b + c contracted into one rounding (FMA): the fixed-step memory's pass, compiled for several
# instruction sets, gives the same bits on each (engine/laws/fractional/FixedStepMemory.cpp), and a
# build for a newer -march computes what the x86-64 baseline (which has no FMA) computes. Every
# engine library takes it, so no physics is rounded differently from one folder to the next.
function(fracviz_engine_library name)
  cmake_parse_arguments(PARSE_ARGV 1 lib "" "" "SOURCES;LINKS")
  add_library(${name} STATIC ${lib_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${lib_LINKS} PRIVATE fracviz_options)
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_compile_options(${name} PRIVATE -ffp-contract=off)
endfunction()

# Bodies, contact geometry and frames, totals of the motion, the checkpoint archive.
fracviz_engine_library(fracviz_core
  SOURCES core/ContactGeometry.cpp core/ContactFrame.cpp core/MotionTotals.cpp core/StateArchive.cpp core/NumberText.cpp
  LINKS Eigen3::Eigen)

# The normal laws and their registry; laws/fractional/ holds the fractional law with its memories.
fracviz_engine_library(fracviz_laws
  SOURCES laws/LinearLaw.cpp laws/KuwabaraKonoLaw.cpp laws/WaltonBraunLaw.cpp laws/HertzLaw.cpp laws/LawRegistry.cpp laws/LawCalibration.cpp
          laws/fractional/FractionalMemory.cpp laws/fractional/FastFractionalMemory.cpp
          laws/fractional/FixedStepMemory.cpp laws/fractional/SumOfExponentials.cpp laws/fractional/FractionalLaw.cpp
          laws/fractional/ConversionDegreeRule.cpp
  LINKS fracviz_core GSL::gsl)

# Tangential mechanics: torsion-sliding, rolling and static friction.
fracviz_engine_library(fracviz_friction
  SOURCES friction/Friction.cpp friction/TorsionSlidingFunctions.cpp friction/CompleteEllipticIntegrals.cpp
  LINKS fracviz_core GSL::gsl)

# Locating an event inside a step: by bracketing (the event engine) and on a drift (the packing engine).
fracviz_engine_library(fracviz_events
  SOURCES events/EventLocator.cpp events/DriftCrossing.cpp
  LINKS fracviz_core GSL::gsl)

# The contact model both engines drive: its lifecycle, the collision record and log, the outcome,
# and a contact stepped at a fixed step (the packing engine's and the LAMMPS styles').
fracviz_engine_library(fracviz_contact
  SOURCES contact/CollisionRecord.cpp contact/CollisionOutcome.cpp contact/EngineArchive.cpp
          contact/LargePageAllocator.cpp contact/ContactLifecycle.cpp contact/IdOrderRelease.cpp contact/FixedStepContact.cpp
          contact/FixedStepFriction.cpp
  LINKS fracviz_laws fracviz_friction fracviz_events)

# What a run drives, whichever engine computes it.
add_library(fracviz_simulation INTERFACE)
target_link_libraries(fracviz_simulation INTERFACE fracviz_contact)

# The event engine: the paper's steps, every collision event located system-wide.
fracviz_engine_library(fracviz_world
  SOURCES world/World.cpp world/Integrator.cpp world/LinkedCells.cpp world/TouchingPairs.cpp
  LINKS fracviz_simulation fracviz_events)

# The packing engine: fixed steps for dense packings, with its neighbour list and threads.
fracviz_engine_library(fracviz_packing
  SOURCES packing/PackingWorld.cpp packing/NeighbourList.cpp packing/BalancedBlocks.cpp
  LINKS fracviz_simulation fracviz_events)
# Its loops (engine/packing/Parallel.hpp); without OpenMP (clang without libomp) they run on one thread.
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(fracviz_packing PRIVATE OpenMP::OpenMP_CXX)
endif()

# Experiments built on the event engine: calibration, the column study, head-on collisions, the hard-sphere line.
fracviz_engine_library(fracviz_studies
  SOURCES studies/Calibration.cpp studies/ColumnExperiment.cpp studies/HeadOnCollision.cpp studies/HardSphereLine.cpp
  LINKS fracviz_world)

add_library(fracviz_engine INTERFACE)
target_link_libraries(fracviz_engine INTERFACE fracviz_world fracviz_packing fracviz_studies)
