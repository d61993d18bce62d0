#pragma once
// How this fracviz was built, recorded with every result (summary.json "build", run.h5 @build) so
// a run can be reproduced: compiler, build type, optimisation flags, sanitizers.
#include <string>

namespace fracviz {

// E.g. "GNU 12.2.0, Release (-O3 -DNDEBUG), sanitizers off".
const std::string& buildDescription();

}  // namespace fracviz
