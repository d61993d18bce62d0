#pragma once
// A page of x-y charts in a grid (VTK's vtkChartXY in a vtkContextView, drawn off-screen): the
// layout the paper's plotted figures share. Each panel has a title, axis titles and a legend; each
// series a label, a colour and a solid or dashed pen. The page is written as PNG and as the CSV of
// exactly the numbers it draws.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace fracviz::render {

using Rgb = std::array<unsigned char, 3>;

struct Series {
  std::string label;
  std::vector<double> x, y;
  Rgb colour{0, 0, 0};
  bool dashed = false;
  bool markers = false;   // a marker at every point as well as the line
  bool segments = false;  // points (0,1), (2,3), ... are separate segments instead of one polyline
};

struct Panel {
  std::string title, xTitle, yTitle;
  std::vector<Series> series;
  std::optional<std::pair<double, double>> xRange, yRange;  // default: fitted to the data
  // Labelled ticks instead of numbers on the y axis (e.g. the pairs of Fig. 8).
  std::vector<std::pair<double, std::string>> yTicks;
  bool legend = true;
  enum class LegendPlace { TopRight, CenterRight, BottomRight } legendPlace = LegendPlace::TopRight;
};

class ChartPage {
 public:
  ChartPage(std::string title, int rows, int columns);
  Panel& panel(int row, int column);  // row 0 is the top row

  // Draws the page at width x height pixels into `png` (atomically).
  void drawPng(const std::filesystem::path& png, int width, int height) const;
  // Writes `panel,x_title,y_title,series,x,y`, one row per point drawn, full precision (atomically).
  void writeCsv(const std::filesystem::path& csv) const;

 private:
  std::string title_;
  int rows_, columns_;
  std::vector<Panel> panels_;  // row-major
};

// Distinct colours for the curves of a panel (ColorBrewer "Set1" through vtkColorSeries, without
// its yellow, which is unreadable on white): 8 colours, then they repeat.
Rgb categoryColour(std::size_t index);

}  // namespace fracviz::render
