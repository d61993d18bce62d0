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
if(FRACVIZ_SANITIZE)
  # -O1, as ASan's documentation advises: at -O0 Eigen is so slow that one friction test took 575 s
  # under the sanitizers (39 s at -O1; 1.2 s in Release). At -O1 with -fsanitize=address, GCC 12
  # warns "may be used uninitialized" inside libstdc++'s <regex>, which it does not at -O0 or in
  # Release (where the warning stays on).
  target_compile_options(fracviz_options INTERFACE -O1 -Wno-maybe-uninitialized)
endif()
if(FRACVIZ_FUZZ)
  # libFuzzer's coverage feedback in every library it reaches; fuzz/ links libFuzzer's main.
  target_compile_options(fracviz_options INTERFACE -fsanitize=fuzzer-no-link)
endif()
