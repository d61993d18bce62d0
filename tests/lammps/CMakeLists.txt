# fracviz-lammps against fracviz, under mpirun (1 and 2 ranks; --oversubscribe for a 2-core machine,
# --allow-run-as-root for CI's root). Only where fracviz-lammps is built (lammps/CMakeLists.txt).
add_executable(lammps_tests test_lammps.cpp)
target_link_libraries(lammps_tests PRIVATE fracviz_catch_main nlohmann_json::nlohmann_json fracviz_options)
target_include_directories(lammps_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(lammps_tests PRIVATE
  FRACVIZ_EXE="$<TARGET_FILE:fracviz>"
  FRACVIZ_LAMMPS_EXE="$<TARGET_FILE:fracviz-lammps>"
  FRACVIZ_DENSE_SCENE_EXE="$<TARGET_FILE:fracviz_dense_scene>"
  FRACVIZ_MPIEXEC="${MPIEXEC_EXECUTABLE}"
  FRACVIZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(lammps_tests fracviz fracviz-lammps fracviz_dense_scene)
# Under ASan, OpenMPI's own allocations at exit would count as leaks: they are not fracviz's.
catch_discover_tests(lammps_tests TEST_PREFIX "'lammps: '"
                     PROPERTIES RUN_SERIAL TRUE ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
