# The paper's figures under regression (docs/figures.md, baselines/README.md): fracviz draws them
# with DISPLAY unset from real runs, each is compared with its baseline, drawing again gives the
# same bytes, a changed conversion degree changes fig4_laws past the tolerance, and --frames draws
# every VTK frame. Included from tests/CMakeLists.txt after render_tests and figure_check.
set(figures_out ${CMAKE_CURRENT_BINARY_DIR}/figures_out)
set(figures_properties ENVIRONMENT_MODIFICATION "DISPLAY=unset:")
# Each figure's picture tolerance, measured (baselines/README.md, "Tolerances").
set(fracviz_tolerances ${CMAKE_CURRENT_SOURCE_DIR}/baselines/tolerances.txt)

# fracviz_figure_scene(NAME SCENE FIGURE...): runs SCENE into figures_out/NAME (the fixture),
# compares each FIGURE with tests/baselines/FIGURE.png and checks that drawing again is identical.
function(fracviz_figure_scene name scene)
  set(out ${figures_out}/${name})
  add_test(NAME "figures: run ${name}"
           COMMAND $<TARGET_FILE:fracviz> ${PROJECT_SOURCE_DIR}/${scene} -o ${out} --force --quiet)
  set_tests_properties("figures: run ${name}" PROPERTIES FIXTURES_SETUP figures_${name} ${figures_properties})
  foreach(figure ${ARGN})
    add_test(NAME "figures: ${figure} matches its baseline"
             COMMAND $<TARGET_FILE:figure_check> compare ${CMAKE_CURRENT_SOURCE_DIR}/baselines/${figure}.png
                     ${out}/figures/${figure}.png --tolerances ${fracviz_tolerances})
    set_tests_properties("figures: ${figure} matches its baseline" PROPERTIES
                         FIXTURES_REQUIRED figures_${name} ${figures_properties})
    # The numbers behind the picture (tests/FigureData.hpp): a curve 1 % off, swapped labels.
    add_test(NAME "figures: ${figure}'s data matches its baseline digest"
             COMMAND $<TARGET_FILE:figure_check> compare-data ${CMAKE_CURRENT_SOURCE_DIR}/baselines/${figure}.digest
                     ${out}/figures/${figure}.csv)
    set_tests_properties("figures: ${figure}'s data matches its baseline digest" PROPERTIES
                         FIXTURES_REQUIRED figures_${name})
    add_test(NAME "figures: ${figure}'s data check fails a curve 1 % off and two swapped labels"
             COMMAND $<TARGET_FILE:figure_check> data-selftest ${out}/figures/${figure}.csv)
    set_tests_properties("figures: ${figure}'s data check fails a curve 1 % off and two swapped labels" PROPERTIES
                         FIXTURES_REQUIRED figures_${name})
  endforeach()
  add_test(NAME "figures: ${name} drawn again is byte-identical"
           COMMAND ${CMAKE_COMMAND} -D CHECK=redraw -D FRACVIZ=$<TARGET_FILE:fracviz>
                   -D SCENE=${PROJECT_SOURCE_DIR}/${scene} -D OUT=${out} "-D FIGURES=${ARGN}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/figures_test.cmake)
  # After the baseline comparisons, which read the same files.
  set_tests_properties("figures: ${name} drawn again is byte-identical" PROPERTIES
                       FIXTURES_REQUIRED figures_${name} RESOURCE_LOCK figures_${name} ${figures_properties})
  # The tolerances hold what they were measured from: another rasterizer's drawing of the figures.
  add_test(NAME "figures: ${name} drawn by Mesa's softpipe rasterizer is within each figure's tolerance"
           COMMAND ${CMAKE_COMMAND} -D CHECK=softpipe -D FRACVIZ=$<TARGET_FILE:fracviz>
                   -D FIGURE_CHECK=$<TARGET_FILE:figure_check> -D SCENE=${PROJECT_SOURCE_DIR}/${scene} -D OUT=${out}
                   -D BASELINES=${CMAKE_CURRENT_SOURCE_DIR}/baselines -D TOLERANCES=${fracviz_tolerances}
                   "-D FIGURES=${ARGN}" -P ${CMAKE_CURRENT_SOURCE_DIR}/figures_test.cmake)
  set_tests_properties("figures: ${name} drawn by Mesa's softpipe rasterizer is within each figure's tolerance"
                       PROPERTIES FIXTURES_REQUIRED figures_${name} RESOURCE_LOCK figures_${name} ${figures_properties})
endfunction()

fracviz_figure_scene(two_particle scenes/two_particle.json fig2_fractional_alpha fig3_maps fig4_laws)
fracviz_figure_scene(five_particle scenes/five_particle.json fig6_trajectories fig7_velocities fig8_timeline)
# The standard plots of any run scene, on the spheres in a box.
fracviz_figure_scene(box3d scenes/box3d.json energy contacts collision_rate)
# scenes/column.json takes minutes; its figure is tested on the same study cut to np = 1..8.
fracviz_figure_scene(column_small tests/scenes/column_small.json fig5_column)

# One curve 1 % off: the Table 1 fractional law's force in fig4_laws, within the global 2e-4 that
# served every figure, fails the picture check at fig4_laws' measured tolerance.
add_test(NAME "figures: fig4_laws with one curve's force 1 % larger fails its picture check"
         COMMAND ${CMAKE_COMMAND} -D CHECK=curve_scaled -D FRACVIZ=$<TARGET_FILE:fracviz>
                 -D FIGURE_CHECK=$<TARGET_FILE:figure_check> -D SCENE=${PROJECT_SOURCE_DIR}/scenes/two_particle.json
                 -D OUT=${figures_out}/two_particle -D BASELINES=${CMAKE_CURRENT_SOURCE_DIR}/baselines
                 -D TOLERANCES=${fracviz_tolerances} -D FIGURE=fig4_laws -D VARIANT=table1_fractional
                 -D COLUMN=normal_force -D FACTOR=1.01 -P ${CMAKE_CURRENT_SOURCE_DIR}/figures_test.cmake)
set_tests_properties("figures: fig4_laws with one curve's force 1 % larger fails its picture check" PROPERTIES
                     FIXTURES_REQUIRED figures_two_particle RESOURCE_LOCK figures_two_particle ${figures_properties})

# One input changed (the fractional law's a = 0.3197 -> 0.6): the hash must move past the tolerance.
foreach(name fig4_input fig4_input_changed)
  add_test(NAME "figures: run ${name}"
           COMMAND $<TARGET_FILE:fracviz> ${CMAKE_CURRENT_SOURCE_DIR}/scenes/${name}.json -o ${figures_out}/${name}
                   --force --quiet)
  set_tests_properties("figures: run ${name}" PROPERTIES FIXTURES_SETUP figures_${name} ${figures_properties})
endforeach()
add_test(NAME "figures: a changed conversion degree moves the fig4_laws hash past the tolerance"
         COMMAND ${CMAKE_COMMAND} -D CHECK=changed -D FIGURE_CHECK=$<TARGET_FILE:figure_check> -D TOLERANCES=${fracviz_tolerances}
                 -D OLD=${figures_out}/fig4_input/figures/fig4_laws.png
                 -D NEW=${figures_out}/fig4_input_changed/figures/fig4_laws.png
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/figures_test.cmake)
set_tests_properties("figures: a changed conversion degree moves the fig4_laws hash past the tolerance" PROPERTIES
                     FIXTURES_REQUIRED "figures_fig4_input;figures_fig4_input_changed" ${figures_properties})
add_test(NAME "figures: a changed conversion degree changes fig4_laws' data past the tolerance"
         COMMAND ${CMAKE_COMMAND} -D CHECK=data_changed -D FIGURE_CHECK=$<TARGET_FILE:figure_check>
                 -D OLD=${figures_out}/fig4_input/figures/fig4_laws.csv
                 -D NEW=${figures_out}/fig4_input_changed/figures/fig4_laws.csv
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/figures_test.cmake)
set_tests_properties("figures: a changed conversion degree changes fig4_laws' data past the tolerance" PROPERTIES
                     FIXTURES_REQUIRED "figures_fig4_input;figures_fig4_input_changed")

# --frames: one PNG per VTK frame, none blank, at the size asked for.
add_test(NAME "figures: --frames draws every VTK frame of a variant"
         COMMAND ${CMAKE_COMMAND} -D CHECK=frames -D FRACVIZ=$<TARGET_FILE:fracviz>
                 -D FIGURE_CHECK=$<TARGET_FILE:figure_check> -D SCENE=${CMAKE_CURRENT_SOURCE_DIR}/scenes/box3d.json
                 -D OUT=${figures_out}/frames -P ${CMAKE_CURRENT_SOURCE_DIR}/figures_test.cmake)
set_tests_properties("figures: --frames draws every VTK frame of a variant" PROPERTIES ${figures_properties})
