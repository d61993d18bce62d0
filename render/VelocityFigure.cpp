#include "render/VelocityFigure.hpp"

#include "render/ChartPage.hpp"
#include "render/ResultTable.hpp"

#include <array>
#include <stdexcept>

namespace fracviz::render {

void drawVelocities(const FigureRequest& request) {
  const std::string who = "particle " + std::to_string(request.particle);
  ChartPage page("Fig. 7: velocities of " + who + " (dashed: " + request.label(0) + ", solid: " + request.label(1) + ")",
                 1, 2);
  const std::array<Rgb, 3> componentColour{Rgb{228, 26, 28}, Rgb{77, 175, 74}, Rgb{55, 126, 184}};
  const std::array<const char*, 3> axes{"x", "y", "z"};
  Panel& linear = page.panel(0, 0);
  linear.title = "linear velocity of " + who;
  linear.yTitle = "velocity (m/s)";
  Panel& angular = page.panel(0, 1);
  angular.title = "angular velocity of " + who;
  angular.yTitle = "angular velocity (rad/s)";
  linear.xTitle = angular.xTitle = "time (s)";

  for (std::size_t v = 0; v < request.variants.size(); ++v) {
    const FigureVariant& variant = request.variants[v];
    const std::string& label = request.label(v);
    const auto table = ResultTable::read(variant.directory / "particles.csv");
    const auto time = table.numbers("time"), id = table.numbers("id");
    for (std::size_t c = 0; c < 3; ++c) {
      const auto vel = table.numbers(std::string("v") + axes[c]);
      const auto omega = table.numbers(std::string("w") + axes[c]);
      Series sv{std::string("v") + axes[c] + ", " + label, {}, {}, componentColour[c], v == 0};
      Series sw{std::string("w") + axes[c] + ", " + label, {}, {}, componentColour[c], v == 0};
      for (std::size_t i = 0; i < table.rows(); ++i)
        if (static_cast<int>(id[i]) == request.particle) {
          sv.x.push_back(time[i]);
          sv.y.push_back(vel[i]);
          sw.x.push_back(time[i]);
          sw.y.push_back(omega[i]);
        }
      if (sv.x.empty())
        throw std::runtime_error((variant.directory / "particles.csv").string() + ": no rows of " + who);
      linear.series.push_back(std::move(sv));
      angular.series.push_back(std::move(sw));
    }
  }
  page.writeCsv(request.csv);
  page.drawPng(request.png, request.width, request.height);
}

}  // namespace fracviz::render
