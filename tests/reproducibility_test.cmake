# The same scene run twice on the same build gives the same results (docs/scenes.md, "Reproducibility"):
# every CSV, JSON, VTK file byte for byte, and every dataset and attribute of run.h5
# (compare_outputs.cmake). Run as
#   cmake -D FRACVIZ=<exe> -D SCENE=<scene> -D OUT=<dir> [-D ARGS=<extra;args>] [-D H5DIFF=<exe>] -P this
foreach(run first second)
  file(REMOVE_RECURSE "${OUT}/${run}")
  execute_process(COMMAND "${FRACVIZ}" "${SCENE}" -o "${OUT}/${run}" --quiet --no-figures ${ARGS}
                  RESULT_VARIABLE code ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "fracviz failed (${code}): ${err}")
  endif()
endforeach()

set(FIRST "${OUT}/first")
set(SECOND "${OUT}/second")
include("${CMAKE_CURRENT_LIST_DIR}/compare_outputs.cmake")
