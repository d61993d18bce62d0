# The safety suite (docs/scenes.md, "What fracviz promises about your files"): the user's files, the
# output folder's ownership, restarts, symbolic links, signals, full disks and hostile input, each
# case run against the fracviz binary as a user would. `ctest -L safety` runs it alone; CI runs it
# in the release and the ASan + UBSan builds. Cases that need root (a small tmpfs, another user)
# skip with the reason printed where that is not possible.
file(GLOB fracviz_safety_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/test_*.cpp)
add_executable(safety_tests ${fracviz_safety_sources})
target_link_libraries(safety_tests PRIVATE fracviz_engine fracviz_scene fracviz_results fracviz_catch_main fracviz_options HDF5::HDF5)
target_include_directories(safety_tests PRIVATE ${CMAKE_CURRENT_LIST_DIR}/..)
target_compile_definitions(safety_tests PRIVATE
  FRACVIZ_EXE="$<TARGET_FILE:fracviz>"
  FRACVIZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FRACVIZ_VERSION="${PROJECT_VERSION}")
add_dependencies(safety_tests fracviz)
catch_discover_tests(safety_tests TEST_PREFIX "'safety: '" PROPERTIES LABELS safety)
