# Scene files (docs/scenes.md) -> validated engine configuration.
find_package(nlohmann_json 3 REQUIRED)

add_library(fracviz_scene STATIC JsonReader.cpp FrictionReader.cpp SceneLoader.cpp SelectVariants.cpp WorldBuilder.cpp ColumnStudy.cpp
  FigureSpec.cpp)
target_include_directories(fracviz_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fracviz_scene PUBLIC fracviz_engine nlohmann_json::nlohmann_json PRIVATE fracviz_options)
target_compile_features(fracviz_scene PUBLIC cxx_std_20)
