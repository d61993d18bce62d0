# The fracviz command line.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_executable(fracviz main.cpp Run.cpp ProgressBar.cpp OutputDirectory.cpp StopSignal.cpp
  ColumnStudyRun.cpp CalibrateCommand.cpp ExportLammpsCommand.cpp DrawFigures.cpp OutputEstimate.cpp TimeStepCheck.cpp
  SlowRunCheck.cpp)
target_include_directories(fracviz PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(fracviz PRIVATE FRACVIZ_VERSION="${PROJECT_VERSION}")
target_link_libraries(fracviz PRIVATE fracviz_scene fracviz_results fracviz_render CLI11::CLI11 fracviz_options)
