# Scene loading, result writers and the fracviz command line. include()d from tests/CMakeLists.txt,
# which has found Catch2 and included Catch.
find_package(nlohmann_json 3 REQUIRED)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOXMLParser)
find_package(HDF5 REQUIRED COMPONENTS C)

# A Catch2 executable that runs the fracviz binary: it knows where the binary, the sources and the
# version are. The prefix is "app: " (ctest -R 'app: '). Catch.cmake hands it to a script as
# `cmake -D TEST_PREFIX=...`, and cmake -D strips trailing blanks from a value unless it is enclosed
# in single quotes, so the quotes keep the space (without them the tests would be named "app:...").
function(fracviz_app_tests name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE fracviz_scene fracviz_results fracviz_catch_main fracviz_options)
  target_compile_definitions(${name} PRIVATE
    FRACVIZ_EXE="$<TARGET_FILE:fracviz>"
    FRACVIZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FRACVIZ_VERSION="${PROJECT_VERSION}")
  add_dependencies(${name} fracviz)
  catch_discover_tests(${name} TEST_PREFIX "'app: '")
endfunction()

fracviz_app_tests(app_tests
  ${CMAKE_CURRENT_LIST_DIR}/test_scene_loader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_cli.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_progress.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_friction_convergence.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_paper_claims.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_slow_run.cpp
  ${PROJECT_SOURCE_DIR}/app/ProgressBar.cpp
  ${PROJECT_SOURCE_DIR}/app/SlowRunCheck.cpp)

# The VTK and HDF5 outputs read back with VTK's readers and the HDF5 C API, and the interrupt test.
fracviz_app_tests(output_tests
  ${CMAKE_CURRENT_LIST_DIR}/test_output_vtk_hdf5.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_interrupt.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_restart.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_record_pieces.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_packing_scene.cpp
  ${CMAKE_CURRENT_LIST_DIR}/test_collision_stream.cpp
  ${CMAKE_CURRENT_LIST_DIR}/FigureData.cpp)
target_link_libraries(output_tests PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOXMLParser HDF5::HDF5)
# scripts/paraview_open.py's plan is read with VTK's Python module (Debian: python3-vtk9, which
# scripts/install-deps.sh installs), in the system's Python.
find_program(FRACVIZ_PYTHON_VTK python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(FRACVIZ_PYTHON_VTK)
  execute_process(COMMAND ${FRACVIZ_PYTHON_VTK} -c "import vtkmodules.vtkIOXML" RESULT_VARIABLE fracviz_python_vtk_missing
                  OUTPUT_QUIET ERROR_QUIET)
endif()
if(FRACVIZ_PYTHON_VTK AND NOT fracviz_python_vtk_missing)
  target_compile_definitions(output_tests PRIVATE FRACVIZ_PYTHON_VTK="${FRACVIZ_PYTHON_VTK}")
else()
  message(WARNING "python3-vtk9 not found: the test of scripts/paraview_open.py is not built")
endif()

# --movie: the movie decoded by FFmpeg's libraries (Debian: libavformat-dev, libavcodec-dev).
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFmpegDecode REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)
fracviz_app_tests(movie_tests ${CMAKE_CURRENT_LIST_DIR}/test_movie.cpp)
target_link_libraries(movie_tests PRIVATE fracviz_render PkgConfig::FFmpegDecode)
target_include_directories(movie_tests PRIVATE ${CMAKE_CURRENT_LIST_DIR})
