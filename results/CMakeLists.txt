# Result writers (docs/scenes.md, docs/output-format.md): timeseries.csv, collisions.csv,
# summary.json, the VTK XML frames and run.h5, every file written atomically.
find_package(nlohmann_json 3 REQUIRED)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonMisc IOXML)
find_package(HDF5 REQUIRED COMPONENTS C)

# collisions.csv and the file rules it is written by, apart: fracviz-lammps writes it too, without
# VTK, HDF5 or the scenes.
add_library(fracviz_collision_csv STATIC AtomicFile.cpp OwnFile.cpp CsvNumber.cpp CollisionLogWriter.cpp)
target_include_directories(fracviz_collision_csv PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fracviz_collision_csv PUBLIC fracviz_contact PRIVATE fracviz_options)
target_compile_features(fracviz_collision_csv PUBLIC cxx_std_20)

add_library(fracviz_results STATIC
  TimeSeriesWriter.cpp CollisionStream.cpp CollisionTally.cpp SummaryWriter.cpp LammpsInput.cpp
  FrameSchedule.cpp ParticleLoads.cpp ContactOutput.cpp WallQuad.cpp PvdCollection.cpp VtkFrameWriter.cpp Hdf5RunWriter.cpp
  FrameEnergies.cpp
  RunRecorder.cpp ParticleSeriesWriter.cpp BuildInfo.cpp Hdf5Objects.cpp CheckpointFile.cpp RunFolder.cpp RunLayout.cpp)
# What BuildInfo.cpp records of this build (summary.json, run.h5).
string(TOUPPER "${CMAKE_BUILD_TYPE}" fracviz_build_type_upper)
string(STRIP "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${fracviz_build_type_upper}}" fracviz_build_flags)
set_source_files_properties(BuildInfo.cpp PROPERTIES COMPILE_DEFINITIONS
  "FRACVIZ_COMPILER=\"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\";FRACVIZ_BUILD_TYPE=\"${CMAKE_BUILD_TYPE}\";FRACVIZ_BUILD_FLAGS=\"${fracviz_build_flags}\";FRACVIZ_SANITIZERS=\"$<IF:$<BOOL:${FRACVIZ_SANITIZE}>,address+undefined,off>\"")
target_include_directories(fracviz_results PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fracviz_results PUBLIC fracviz_engine fracviz_scene fracviz_collision_csv nlohmann_json::nlohmann_json
                                      PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::CommonMisc VTK::IOXML HDF5::HDF5
                                              fracviz_options)
target_compile_features(fracviz_results PUBLIC cxx_std_20)
