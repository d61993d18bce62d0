#include "render/Figures.hpp"

#include "render/ColumnFigure.hpp"
#include "render/RunPlots.hpp"
#include "render/TimelineFigure.hpp"
#include "render/TrajectoryFigure.hpp"
#include "render/TwoBodyFigures.hpp"
#include "render/VelocityFigure.hpp"

#include <map>
#include <stdexcept>

namespace fracviz::render {

void drawFigure(const FigureRequest& request) {
  static const std::map<std::string, void (*)(const FigureRequest&)> draw{
      {"fig2_fractional_alpha", drawFractionalAlpha}, {"fig3_maps", drawMaps},
      {"fig4_laws", drawLaws},                        {"fig5_column", drawColumn},
      {"fig6_trajectories", drawTrajectories},        {"fig7_velocities", drawVelocities},
      {"fig8_timeline", drawTimeline},
      {"energy", drawEnergy},                         {"contacts", drawContacts},
      {"collision_rate", drawCollisionRate}};
  const auto found = draw.find(request.name);
  if (found == draw.end()) throw std::invalid_argument("no figure named " + request.name);
  found->second(request);
}

}  // namespace fracviz::render
