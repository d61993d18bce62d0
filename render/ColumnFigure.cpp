#include "render/ColumnFigure.hpp"

#include "render/ChartPage.hpp"
#include "render/ResultTable.hpp"

#include <algorithm>

namespace fracviz::render {

void drawColumn(const FigureRequest& request) {
  const auto table = ResultTable::read(request.studyDirectory / "energy_lost.csv");
  const auto& law = table.text("law");
  const auto np = table.numbers("np"), lost = table.numbers("energy_lost");

  ChartPage page("Fig. 5: energy lost by a column of np spheres hitting a plate", 1, 1);
  Panel& panel = page.panel(0, 0);
  panel.title = "energy lost, eq. 48";
  panel.xTitle = "number of particles in the column np";
  panel.yTitle = "energy lost (fraction of the initial kinetic energy)";
  panel.legendPlace = Panel::LegendPlace::CenterRight;  // the event-driven curve rises to the top right
  std::vector<std::string> laws;  // in the order of the study
  for (const auto& name : law)
    if (std::find(laws.begin(), laws.end(), name) == laws.end()) laws.push_back(name);
  for (std::size_t k = 0; k < laws.size(); ++k) {
    const bool eventDriven = laws[k] == "event-driven";
    Series s{laws[k], {}, {}, eventDriven ? Rgb{0, 0, 0} : categoryColour(k), eventDriven, true};
    for (std::size_t i = 0; i < table.rows(); ++i)
      if (law[i] == laws[k]) {
        s.x.push_back(np[i]);
        s.y.push_back(lost[i]);
      }
    panel.series.push_back(std::move(s));
  }
  page.writeCsv(request.csv);
  page.drawPng(request.png, request.width, request.height);
}

}  // namespace fracviz::render
