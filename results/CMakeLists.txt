# Result writers: timeseries.csv, collisions.csv, summary.json (docs/scenes.md), written atomically.
find_package(nlohmann_json 3 REQUIRED)

add_library(fracviz_results STATIC
  AtomicFile.cpp CsvNumber.cpp TimeSeriesWriter.cpp CollisionLogWriter.cpp SummaryWriter.cpp)
target_include_directories(fracviz_results PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fracviz_results PUBLIC fracviz_engine fracviz_scene nlohmann_json::nlohmann_json
                                      PRIVATE fracviz_options)
target_compile_features(fracviz_results PUBLIC cxx_std_20)
