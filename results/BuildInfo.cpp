#include "results/BuildInfo.hpp"

#if !defined(FRACVIZ_COMPILER) || !defined(FRACVIZ_BUILD_TYPE) || !defined(FRACVIZ_BUILD_FLAGS) || \
    !defined(FRACVIZ_SANITIZERS)
#error "the build must define FRACVIZ_COMPILER, FRACVIZ_BUILD_TYPE, FRACVIZ_BUILD_FLAGS and FRACVIZ_SANITIZERS"
#endif

namespace fracviz {

const std::string& buildDescription() {
  static const std::string text = std::string(FRACVIZ_COMPILER) + ", " + FRACVIZ_BUILD_TYPE + " (" +
                                  FRACVIZ_BUILD_FLAGS + "), sanitizers " + FRACVIZ_SANITIZERS;
  return text;
}

}  // namespace fracviz
