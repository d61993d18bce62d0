find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(fracviz_catch_main OBJECT catch_main.cpp)
target_link_libraries(fracviz_catch_main PUBLIC Catch2::Catch2)

# Physics and engine tests: the engine library alone.
add_executable(engine_tests
  test_geometry.cpp
  test_laws.cpp
  test_collision_events.cpp
  test_event_locator.cpp
  test_event_location.cpp
  test_fractional.cpp
  test_multiparticle.cpp
  test_calibration.cpp
  test_event_driven.cpp
  test_column.cpp
  test_complete_elliptic_integrals.cpp
  test_friction_functions.cpp
  test_friction.cpp
  test_held_contacts.cpp
  test_checkpoint_state.cpp
  test_fast_memory.cpp
  test_fixed_step_memory.cpp
  test_packing.cpp
  test_balanced_blocks.cpp
  test_large_pages.cpp
  test_laws_both_engines.cpp
  AllocationCount.cpp)
target_link_libraries(engine_tests PRIVATE fracviz_engine fracviz_catch_main fracviz_options)
# The quotes survive catch_discover_tests' cmake -D round trip, which would strip the trailing space.
catch_discover_tests(engine_tests TEST_PREFIX "'engine: '")

# Scene loading, result writers and the command line (scene/, results/, app/).
include(${CMAKE_CURRENT_SOURCE_DIR}/app_tests.cmake OPTIONAL)

# The safety suite: the user's files, restarts, links, signals, full disks (safety/CMakeLists.txt).
add_subdirectory(safety)

# Drawing off-screen and comparing pictures (render/): OSMesa, no display needed.
add_executable(render_tests test_render.cpp)
target_link_libraries(render_tests PRIVATE fracviz_render fracviz_catch_main fracviz_options)
# DISPLAY is removed for these tests: they must draw without X. (Under the sanitizers, the blocks
# Mesa's OSMesa never frees are suppressed by render/OffscreenContext.cpp itself.)
set(fracviz_render_test_properties ENVIRONMENT_MODIFICATION "DISPLAY=unset:")
catch_discover_tests(render_tests TEST_PREFIX "'render: '" PROPERTIES ${fracviz_render_test_properties})

# The figure baselines (baselines/README.md): the comparison tool and checks of it on pictures it
# draws itself (the figures' own baseline tests are added with the figures).
add_executable(figure_check figure_check.cpp FigureData.cpp)
target_link_libraries(figure_check PRIVATE fracviz_render fracviz_options)
target_include_directories(figure_check PRIVATE ${PROJECT_SOURCE_DIR})
set(selftest_dir ${CMAKE_CURRENT_BINARY_DIR}/figure_check_selftest)
foreach(check selftest same changed blank missing script)
  add_test(NAME "figure_check: ${check}"
           COMMAND ${CMAKE_COMMAND} -D FIGURE_CHECK=$<TARGET_FILE:figure_check> -D DIR=${selftest_dir}
                   -D CHECK=${check} -D SCRIPT=${PROJECT_SOURCE_DIR}/scripts/update-baselines.sh
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/figure_check_test.cmake)
  if(check STREQUAL "selftest")
    set_tests_properties("figure_check: ${check}" PROPERTIES FIXTURES_SETUP figure_check_pictures)
  else()
    set_tests_properties("figure_check: ${check}" PROPERTIES FIXTURES_REQUIRED figure_check_pictures)
  endif()
  set_tests_properties("figure_check: ${check}" PROPERTIES ${fracviz_render_test_properties})
endforeach()

# docs/gallery.md's pictures and scenes are in the tree (scripts/gallery.sh writes them).
add_test(NAME "docs: the gallery's pictures and scenes are in the repository"
         COMMAND ${CMAKE_COMMAND} -D SOURCE=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/gallery_test.cmake)

# The paper's figures against their baselines, drawn from real runs of the scenes.
include(${CMAKE_CURRENT_SOURCE_DIR}/figures.cmake)

# The same scene twice gives the same bytes (docs/scenes.md, "Reproducibility"): spheres and walls
# in a box, and the hysteretic and fractional laws (the fractional memory) head-on.
find_program(FRACVIZ_H5DIFF h5diff)
if(NOT FRACVIZ_H5DIFF)
  message(WARNING "h5diff (hdf5-tools) not found: the reproducibility tests compare no run.h5")
endif()
foreach(case box3d two_particle)
  if(case STREQUAL "box3d")
    set(scene ${CMAKE_CURRENT_SOURCE_DIR}/scenes/box3d.json)
    set(args "")
  else()
    set(scene ${PROJECT_SOURCE_DIR}/scenes/two_particle.json)
    set(args "--variant;table1_hysteretic;--variant;table1_fractional")
  endif()
  add_test(NAME "reproducibility: ${case} run twice gives byte-identical results"
           COMMAND ${CMAKE_COMMAND} -D FRACVIZ=$<TARGET_FILE:fracviz> -D SCENE=${scene}
                   -D OUT=${CMAKE_CURRENT_BINARY_DIR}/reproducibility/${case} "-D ARGS=${args}"
                   -D H5DIFF=${FRACVIZ_H5DIFF} -P ${CMAKE_CURRENT_SOURCE_DIR}/reproducibility_test.cmake)
endforeach()

# Checkpoint and restart: a run stopped with --until, or killed with SIGKILL once it has
# written a checkpoint, and continued with --restart ends with the same files as the uninterrupted
# run, byte for byte (run.h5: by h5diff). Cases: walls and the fractional memory (box3d; and its
# .vtu frames, whose format the restart takes from the checkpoint), friction
# and the particle series (five_particle), several variants with a trace (two_particle), a kill,
# and the packing engine (packing_box: the neighbour list, the fractional memory, two threads).
if(FRACVIZ_H5DIFF)
  set(fracviz_restart_cases
    "box3d|${PROJECT_SOURCE_DIR}/scenes/box3d.json|0.02|until:0.05"
    "box3d vtu frames|${PROJECT_SOURCE_DIR}/scenes/box3d.json|0.02|until:0.05|--vtk-format|vtu"
    "five_particle friction|${PROJECT_SOURCE_DIR}/scenes/five_particle.json|0.005|until:0.012|--variant|a=0.01"
    "two_particle three variants|${PROJECT_SOURCE_DIR}/scenes/two_particle.json|0.0003|until:0.0005|--variant|table1_hysteretic|--variant|table1_fractional|--variant|fig2_a=1.1"
    "five_particle killed|${PROJECT_SOURCE_DIR}/scenes/five_particle.json|0.002|kill|--variant|a=0.97"
    "packing engine|${CMAKE_CURRENT_SOURCE_DIR}/scenes/packing_box.json|0.003|until:0.0065|--threads|2"
    "packing engine one thread|${CMAKE_CURRENT_SOURCE_DIR}/scenes/packing_box.json|0.002|until:0.0026|--threads|1")
  foreach(case IN LISTS fracviz_restart_cases)
    string(REPLACE "|" ";" fields "${case}")
    list(POP_FRONT fields name scene every mode)
    string(MAKE_C_IDENTIFIER "${name}" folder)
    add_test(NAME "restart: ${name} (${mode}) ends bit-identical to the uninterrupted run"
             COMMAND ${CMAKE_COMMAND} -E env "CMAKE=${CMAKE_COMMAND}" bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.sh $<TARGET_FILE:fracviz> ${scene}
                     ${CMAKE_CURRENT_BINARY_DIR}/restart/${folder} ${FRACVIZ_H5DIFF} ${every} ${mode} ${fields})
  endforeach()
endif()

# fracviz-lammps: the contact model inside LAMMPS, where it is built.
if(FRACVIZ_LAMMPS)
  add_subdirectory(lammps)
endif()
