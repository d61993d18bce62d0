#pragma once
// Errors and warnings through LAMMPS's Error, always as a std::string: a string literal would pick
// Error's template overload, which hands fmt::format_args to liblammps, whose bundled fmt differs
// from the one these headers are compiled against (lammps/compat/fmt/format.h).
#include <error.h>

#include <string>

namespace fracviz::lammps {

// Every rank stops (the condition holds on all of them).
[[noreturn]] inline void failAll(LAMMPS_NS::Error* error, const std::string& message) {
  error->all(__FILE__, __LINE__, message);
}
// This rank stops the run (a condition found on one rank only).
[[noreturn]] inline void failOne(LAMMPS_NS::Error* error, const std::string& message) {
  error->one(__FILE__, __LINE__, message);
}
inline void warn(LAMMPS_NS::Error* error, const std::string& message) { error->warning(__FILE__, __LINE__, message); }

}  // namespace fracviz::lammps
