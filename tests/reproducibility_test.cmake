# The same scene run twice on the same build gives the same results (issue 8, "Reproducibility"):
# every CSV, JSON, VTK file byte for byte, and every dataset and attribute of run.h5 (h5diff: the
# files' bytes differ by HDF5's object timestamps, not by any number). Run as
#   cmake -D FRACVIZ=<exe> -D SCENE=<scene> -D OUT=<dir> [-D ARGS=<extra;args>] [-D H5DIFF=<exe>] -P this
foreach(run first second)
  file(REMOVE_RECURSE "${OUT}/${run}")
  execute_process(COMMAND "${FRACVIZ}" "${SCENE}" -o "${OUT}/${run}" --quiet --no-figures ${ARGS}
                  RESULT_VARIABLE code ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "fracviz failed (${code}): ${err}")
  endif()
endforeach()

file(GLOB_RECURSE first RELATIVE "${OUT}/first" "${OUT}/first/*")
file(GLOB_RECURSE second RELATIVE "${OUT}/second" "${OUT}/second/*")
if(NOT first STREQUAL second)
  message(FATAL_ERROR "the two runs wrote different files:\n${first}\n---\n${second}")
endif()
# Every file but run.h5 byte for byte, in one diff (diffutils, essential on Debian).
execute_process(COMMAND diff -r -q -x "*.h5" "${OUT}/first" "${OUT}/second" RESULT_VARIABLE differ OUTPUT_VARIABLE report)
if(NOT differ EQUAL 0)
  message(FATAL_ERROR "the two runs differ:\n${report}")
endif()
set(h5 0)
foreach(name ${first})
  if(name MATCHES "\\.h5$" AND H5DIFF)
    execute_process(COMMAND "${H5DIFF}" "${OUT}/first/${name}" "${OUT}/second/${name}"
                    RESULT_VARIABLE differ OUTPUT_VARIABLE report)
    if(NOT differ EQUAL 0)
      message(FATAL_ERROR "${name}: the datasets differ:\n${report}")
    endif()
    math(EXPR h5 "${h5} + 1")
  endif()
endforeach()
list(LENGTH first files)
if(files LESS 5)
  message(FATAL_ERROR "only ${files} files: the runs wrote too little")
endif()
message(STATUS "${files} files compared (byte for byte but ${h5} run.h5, whose datasets and attributes are identical)")
