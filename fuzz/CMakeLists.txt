# The libFuzzer target for the scene loader (fuzz/README.md). Only with FRACVIZ_FUZZ=ON and clang:
# fracviz_options then compiles the engine and scene libraries with ASan + UBSan and libFuzzer's
# coverage instrumentation (-fsanitize=fuzzer-no-link); this target adds libFuzzer's main.
add_executable(fuzz_scene_loader fuzz_scene_loader.cpp json_mutator.cpp)
target_link_libraries(fuzz_scene_loader PRIVATE fracviz_scene fracviz_engine fracviz_options)
target_compile_options(fuzz_scene_loader PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_scene_loader PRIVATE -fsanitize=fuzzer,address,undefined)
