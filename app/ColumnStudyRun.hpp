#pragma once
// Running a column study (Fig. 5) into an output directory:
//   DIR/calibration.csv  the coefficients each law uses, for sphere pairs and for the plate
//   DIR/energy_lost.csv  law, np, energy lost (eq48) once every contact has ended, ...
//   DIR/summary.json     the target, every law's coefficients and its energy lost per np
#include "app/Run.hpp"
#include "scene/ColumnStudy.hpp"

#include <ostream>
#include <string>

namespace fracviz {

// Calibrates every law, then runs np = from..to for each. Stops inside the column being run when
// *options.stop becomes non-zero; the files then hold the columns finished before it and
// complete = false, and the result names the law as `variant` and its np as `time`.
RunResult runColumnStudy(const std::string& sceneName, const ColumnStudySpec& study, const RunOptions& options,
                         std::ostream& report);

}  // namespace fracviz
