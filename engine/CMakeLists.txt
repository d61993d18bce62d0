# The physics library: Eigen + GSL only. No file formats, no rendering, no JSON.
add_library(fracviz_engine STATIC
  ContactGeometry.cpp ContactFrame.cpp LargePageAllocator.cpp
  LinearLaw.cpp KuwabaraKonoLaw.cpp WaltonBraunLaw.cpp FractionalMemory.cpp FastFractionalMemory.cpp FixedStepMemory.cpp
  SumOfExponentials.cpp FractionalLaw.cpp
  CollisionRecord.cpp EventLocator.cpp Integrator.cpp LinkedCells.cpp World.cpp
  HeadOnCollision.cpp Calibration.cpp HardSphereLine.cpp ConversionDegreeRule.cpp
  ColumnExperiment.cpp CompleteEllipticIntegrals.cpp TorsionSlidingFunctions.cpp Friction.cpp StateArchive.cpp
  CollisionOutcome.cpp DriftCrossing.cpp MotionTotals.cpp NeighbourList.cpp PackingWorld.cpp BalancedBlocks.cpp EngineArchive.cpp
  IdOrderRelease.cpp)
target_include_directories(fracviz_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fracviz_engine PUBLIC Eigen3::Eigen GSL::gsl PRIVATE fracviz_options)
target_compile_features(fracviz_engine PUBLIC cxx_std_20)
# No a * b + c contracted into one rounding (FMA): the fixed-step memory's pass, compiled for several
# instruction sets, gives the same bits on each (engine/FixedStepMemory.cpp), and a build for a newer
# -march computes what the x86-64 baseline (which has no FMA) computes.
target_compile_options(fracviz_engine PRIVATE -ffp-contract=off)
# The packing engine's loops (engine/Parallel.hpp); without OpenMP (clang without libomp) they run on one thread.
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(fracviz_engine PRIVATE OpenMP::OpenMP_CXX)
endif()
