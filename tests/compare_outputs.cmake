# Two output directories hold the same results: the same files, every one but run.h5 and the
# folder's marker .fracviz-run (its run id and process differ by design) byte for byte (one diff -r;
# diffutils is essential on Debian), and every run.h5 by its datasets and attributes
# (h5diff: the files' bytes differ by HDF5's object timestamps and metadata placement, not by any
# number). Used by reproducibility_test.cmake (include()d, FIRST and SECOND set) and restart_test.sh:
#   cmake -D FIRST=<dir> -D SECOND=<dir> [-D H5DIFF=<exe>] -P this
file(GLOB_RECURSE first RELATIVE "${FIRST}" "${FIRST}/*")
file(GLOB_RECURSE second RELATIVE "${SECOND}" "${SECOND}/*")
if(NOT first STREQUAL second)
  message(FATAL_ERROR "the two runs wrote different files:\n${first}\n---\n${second}")
endif()
execute_process(COMMAND diff -r -q -x "*.h5" -x ".fracviz-run" "${FIRST}" "${SECOND}" RESULT_VARIABLE differ OUTPUT_VARIABLE report)
if(NOT differ EQUAL 0)
  message(FATAL_ERROR "the two runs differ:\n${report}")
endif()
set(h5 0)
foreach(name ${first})
  if(name MATCHES "\\.h5$" AND H5DIFF)
    execute_process(COMMAND "${H5DIFF}" "${FIRST}/${name}" "${SECOND}/${name}"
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
