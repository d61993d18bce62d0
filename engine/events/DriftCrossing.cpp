#include "engine/events/DriftCrossing.hpp"

#include <algorithm>
#include <cmath>

namespace fracviz {

double pairCrossing(const Vec3& d, const Vec3& u, double reach, double h) {
  // a s^2 - 2 b s + c = 0 with a = |u|^2, b = d.u, c = |d|^2 - reach^2.
  const double a = u.squaredNorm(), b = d.dot(u), c = d.squaredNorm() - reach * reach;
  const double disc = b * b - a * c;
  if (!(a > 0) || disc < 0) return h;  // no relative motion, or rounding: the crossing is at the start
  const double q = std::sqrt(disc);
  double s;
  if (c < 0)  // inside now: the one positive root, (b + q) / a, written without cancellation
    s = b >= 0 ? (b + q) / a : c / (b - q);
  else  // outside now, inside at the start: the smaller positive root, (b - q) / a
    s = b > 0 ? c / (b + q) : h;
  return std::clamp(s, 0.0, h);
}

double wallCrossing(double overlap, double rate, double h) {
  if (!(rate != 0)) return h;
  return std::clamp(overlap / rate, 0.0, h);
}

double interpolatedCrossing(double before, double after, double h) {
  const double span = before - after;
  if (!(span != 0)) return 0;
  return std::clamp(h * -after / span, 0.0, h);
}

}  // namespace fracviz
