#pragma once
// The LAMMPS headers of Debian 12 include <fmt/format.h> and call fmt::make_args_checked, which the
// fmt 7 bundled inside liblammps has and Debian's fmt 9 does not. This header stands first on the
// include path of fracviz-lammps: it includes fmt 9 and adds that one function, so that the headers
// compile. Nothing here calls a LAMMPS function that takes fmt::format_args across the boundary
// (the two fmt versions differ in layout): only the std::string overloads.
#include_next <fmt/format.h>

namespace fmt {
template <typename... Args, typename S>
auto make_args_checked(const S&, const Args&... args) {
  return fmt::make_format_args(args...);
}
}  // namespace fmt
