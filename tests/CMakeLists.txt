find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(fracviz_catch_main OBJECT catch_main.cpp)
target_link_libraries(fracviz_catch_main PUBLIC Catch2::Catch2)

# Physics and engine tests: the engine library alone.
add_executable(engine_tests
  test_geometry.cpp
  test_laws.cpp
  test_collision_events.cpp
  test_fractional.cpp
  test_multiparticle.cpp
  test_calibration.cpp
  test_event_driven.cpp
  test_column.cpp
  test_friction_functions.cpp
  test_friction.cpp)
target_link_libraries(engine_tests PRIVATE fracviz_engine fracviz_catch_main fracviz_options)
# The quotes survive catch_discover_tests' cmake -D round trip, which would strip the trailing space.
catch_discover_tests(engine_tests TEST_PREFIX "'engine: '")

# Scene loading, result writers and the command line (scene/, results/, app/).
include(${CMAKE_CURRENT_SOURCE_DIR}/app_tests.cmake OPTIONAL)
