#include "engine/contact/ContactLifecycle.hpp"

#include <sstream>
#include <stdexcept>

namespace fracviz {

void refuseOverlap(const std::string& what, double overlap, double touch, double t) {
  std::ostringstream msg;
  msg << what << " overlap by " << overlap << " m at t = " << t << " (touching allows " << touch << " m)";
  throw std::invalid_argument(msg.str());
}

}  // namespace fracviz
