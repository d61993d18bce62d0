# Benchmark helpers (issue 7). The scene generator is plain C++20 (standard library only).
add_executable(fracviz_dense_scene dense_scene.cpp)
target_link_libraries(fracviz_dense_scene PRIVATE fracviz_options)
# Exact vs fast fractional memory, ns per step at contact ages 1e2..1e5 (docs/numerics.md, "Fast memory").
add_executable(fracviz_fractional_memory_bench fractional_memory_bench.cpp)
target_link_libraries(fracviz_fractional_memory_bench PRIVATE fracviz_engine fracviz_options)
