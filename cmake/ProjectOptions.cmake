# One interface target carries the project's compile settings, so no flag is set globally.
add_library(fracviz_options INTERFACE)
target_compile_features(fracviz_options INTERFACE cxx_std_20)
target_compile_options(fracviz_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wnull-dereference -Wdouble-promotion)
if(FRACVIZ_SANITIZE OR FRACVIZ_FUZZ)
  target_compile_options(fracviz_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(fracviz_options INTERFACE -fsanitize=address,undefined)
endif()
if(FRACVIZ_FUZZ)
  # libFuzzer's coverage feedback in every library it reaches; fuzz/ links libFuzzer's main.
  target_compile_options(fracviz_options INTERFACE -fsanitize=fuzzer-no-link)
endif()
