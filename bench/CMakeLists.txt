# Benchmark helpers. The scene generator is plain C++20 (standard library only).
add_executable(fracviz_dense_scene dense_scene.cpp)
target_link_libraries(fracviz_dense_scene PRIVATE fracviz_options)
# Exact vs fast fractional memory, ns per step at contact ages 1e2..1e5 (docs/numerics.md, "Fast memory").
add_executable(fracviz_fractional_memory_bench fractional_memory_bench.cpp)
target_link_libraries(fracviz_fractional_memory_bench PRIVATE fracviz_engine fracviz_options)
# The packing engine alone on a scene, ns per particle-step (bench/dense.sh's fracviz "packing" rows).
add_executable(fracviz_packing_run packing_run.cpp)
target_link_libraries(fracviz_packing_run PRIVATE fracviz_engine fracviz_scene fracviz_collision_csv fracviz_options)
# FixedStepMemory::advance() alone over records laid out with gaps and prefetched or not, ns per call
# (docs/performance.md, "Where the fractional law's time goes").
add_executable(fracviz_record_layout record_layout.cpp)
target_link_libraries(fracviz_record_layout PRIVATE fracviz_engine fracviz_options)
# The complete elliptic integrals of the torsion-sliding law, the engine's against GSL's, ns per pair
# (docs/performance.md, "Friction: the elliptic integrals and the serial pass").
add_executable(fracviz_elliptic_integrals elliptic_integrals.cpp)
target_link_libraries(fracviz_elliptic_integrals PRIVATE fracviz_engine fracviz_options)
