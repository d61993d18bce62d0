#pragma once
// The conversion degree a as a function of the number of colliding bodies (Fig. 5: "a depending on
// nc"). The paper writes a'(nc) ~ 1 + exp(-nc); the two readings are offered, both normalised so
// that a binary collision (nc = 2) has the calibrated value `base`:
//   constant:    a = base
//   scale:       a(nc) = base (1 + exp(-nc)) / (1 + exp(-2))                  (a' read as "a is proportional to")
//   derivative:  a(nc) = base + slope [(nc - 2) + exp(-2) - exp(-nc)]        (a' read as da/dnc = slope (1 + exp(-nc)))
// The result is capped at `ceiling` (< 1, so every collision can still end by Def. 2).
// nc: the bodies (spheres and walls) in the connected cluster of collisions going on when the
// collision begins, this one included (docs/physics.md).
#include <string_view>

namespace fracviz {

struct ConversionDegreeRule {
  enum class Kind { Constant, Scale, Derivative };
  Kind kind = Kind::Constant;
  double base = 0;
  double slope = 0;       // derivative reading only
  double ceiling = 0.95;

  double at(int clusterSize) const;
  static ConversionDegreeRule constant(double a) { return ConversionDegreeRule{Kind::Constant, a, 0, 0.95}; }
};

std::string_view toString(ConversionDegreeRule::Kind kind);

}  // namespace fracviz
