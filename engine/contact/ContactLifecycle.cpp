#include "engine/contact/ContactLifecycle.hpp"

#include <sstream>
#include <stdexcept>

namespace fracviz {

double admitTouching(double overlap, double smallerRadius, double tolerance, double t,
                     const std::function<std::string()>& what) {
  if (overlap <= 0) return 0;
  const double touch = tolerance * smallerRadius;
  if (overlap > touch) {
    std::ostringstream msg;
    msg << what() << " overlap by " << overlap << " m at t = " << t << " (touching allows " << touch << " m)";
    throw std::invalid_argument(msg.str());
  }
  return overlap;
}

}  // namespace fracviz
