#pragma once
// A number of an input script's command (a keyword's value, a law parameter, a wall's coordinate),
// or an error that names it and what was given.
#include "lammps/LammpsMessages.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace fracviz::lammps {

inline double inputNumber(LAMMPS_NS::Error* error, const std::string& what, const char* text) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    failAll(error, what + " must be a finite number (\"" + text + "\" given)");
  return v;
}

}  // namespace fracviz::lammps
