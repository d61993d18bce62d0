# One check of the figure_check tool (tests/CMakeLists.txt), run as
#   cmake -D FIGURE_CHECK=<exe> -D DIR=<dir> -D CHECK=<selftest|same|changed|blank|missing|script>
#         [-D SCRIPT=scripts/update-baselines.sh] -P this
# selftest draws DIR/{a,b,changed,blank}.png (the fixture of the others); same, changed, blank and
# missing run `figure_check compare` and require its exit code and message; script runs
# update-baselines.sh on a baseline folder of its own in DIR/script (never tests/baselines).
foreach(var FIGURE_CHECK DIR CHECK)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "figure_check_test.cmake: -D ${var}=... is required")
  endif()
endforeach()

# Runs `figure_check ARGN` (or with RUN set, the command ARGN) and requires the exit code and a
# piece of the output.
function(expect expected_code expected_text)
  if(RUN)
    set(command ${ARGN})
  else()
    set(command "${FIGURE_CHECK}" ${ARGN})
  endif()
  execute_process(COMMAND ${command} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${command}\n${out}${err}exit ${code}")
  if(NOT code STREQUAL "${expected_code}")
    message(FATAL_ERROR "expected exit code ${expected_code}, got ${code}")
  endif()
  string(FIND "${out}${err}" "${expected_text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "expected the output to contain '${expected_text}'")
  endif()
endfunction()

if(CHECK STREQUAL "selftest")
  file(REMOVE_RECURSE "${DIR}")
  expect(0 "a.png" selftest "${DIR}")
elseif(CHECK STREQUAL "same")
  # The same chart drawn twice: distance 0, difference 0, exit 0.
  expect(0 "hash distance     0\npixel difference  0.000000\nok: within tolerance"
         compare "${DIR}/a.png" "${DIR}/b.png")
elseif(CHECK STREQUAL "changed")
  # One curve's amplitude 1 -> 0.9: outside the default tolerances, exit 1.
  expect(1 "FAIL: outside tolerance" compare "${DIR}/a.png" "${DIR}/changed.png")
elseif(CHECK STREQUAL "blank")
  expect(1 "FAIL: blank image" compare "${DIR}/a.png" "${DIR}/blank.png")
elseif(CHECK STREQUAL "missing")
  expect(2 "${DIR}/none.png" compare "${DIR}/a.png" "${DIR}/none.png")
elseif(CHECK STREQUAL "script")
  set(work "${DIR}/script")
  file(REMOVE_RECURSE "${work}")
  file(MAKE_DIRECTORY "${work}/baselines" "${work}/out/figures")
  set(RUN ON)
  set(update env "FIGURE_CHECK=${FIGURE_CHECK}" bash "${SCRIPT}" --baselines "${work}/baselines")
  # A new figure is taken only with --add; a blank one never.
  file(COPY_FILE "${DIR}/a.png" "${work}/out/figures/chart.png")
  expect(0 "chart: no baseline" ${update} "${work}/out")
  if(EXISTS "${work}/baselines/chart.png")
    message(FATAL_ERROR "a figure was taken without --add")
  endif()
  file(COPY_FILE "${DIR}/blank.png" "${work}/out/figures/empty.png")
  expect(1 "empty: REFUSED, blank image" ${update} --add "${work}/out")
  if(EXISTS "${work}/baselines/empty.png" OR NOT EXISTS "${work}/baselines/chart.png")
    message(FATAL_ERROR "--add took the blank figure or not the chart")
  endif()
  file(REMOVE "${work}/out/figures/empty.png")
  execute_process(COMMAND "${FIGURE_CHECK}" hash "${DIR}/a.png" OUTPUT_VARIABLE hash_a)
  string(REGEX MATCH "^0x[0-9a-f]+" hash_a "${hash_a}")
  file(READ "${work}/baselines/hashes.txt" hashes)
  if(NOT hashes STREQUAL "chart ${hash_a}\n")
    message(FATAL_ERROR "hashes.txt is '${hashes}', expected 'chart ${hash_a}'")
  endif()
  # A changed figure: --dry-run shows the numbers and writes the difference picture only.
  file(COPY_FILE "${DIR}/changed.png" "${work}/out/figures/chart.png")
  expect(0 "hash distance 1, pixel difference 0.0017" ${update} --dry-run "${work}/out")
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${DIR}/a.png" "${work}/baselines/chart.png"
                  RESULT_VARIABLE same)
  if(NOT same EQUAL 0 OR NOT EXISTS "${work}/out/figures/chart.diff.png")
    message(FATAL_ERROR "--dry-run changed the baseline or wrote no difference picture")
  endif()
  expect(0 "baselines updated" ${update} "${work}/out")
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${DIR}/changed.png" "${work}/baselines/chart.png"
                  RESULT_VARIABLE same)
  file(READ "${work}/baselines/hashes.txt" hashes)
  if(NOT same EQUAL 0 OR hashes STREQUAL "chart ${hash_a}\n")
    message(FATAL_ERROR "the baseline or hashes.txt was not updated: '${hashes}'")
  endif()
else()
  message(FATAL_ERROR "unknown CHECK '${CHECK}'")
endif()
