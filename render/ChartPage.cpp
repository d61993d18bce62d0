#include "render/ChartPage.hpp"

#include "render/OffscreenContext.hpp"
#include "results/AtomicFile.hpp"
#include "results/CsvNumber.hpp"

#include <vtkAxis.h>
#include <vtkBrush.h>
#include <vtkChartLegend.h>
#include <vtkChartXY.h>
#include <vtkColor.h>
#include <vtkColorSeries.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkPen.h>
#include <vtkPlotLine.h>
#include <vtkRenderer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fracviz::render {

namespace {

constexpr int kTitleFont = 26, kPanelTitleFont = 18, kAxisTitleFont = 16, kLabelFont = 13, kLegendFont = 14;

void styleAxis(vtkAxis* axis, const std::string& title) {
  axis->SetTitle(title);
  axis->GetTitleProperties()->SetFontSize(kAxisTitleFont);
  axis->GetTitleProperties()->BoldOff();
  axis->GetLabelProperties()->SetFontSize(kLabelFont);
  axis->SetNotation(vtkAxis::STANDARD_NOTATION);
  axis->SetPrecision(3);
  axis->GetGridPen()->SetColor(225, 225, 225);
}

// Scientific labels where the numbers are very small or large (times in s, overlaps in m).
void chooseNotation(vtkAxis* axis, double low, double high) {
  const double extent = std::max(std::abs(low), std::abs(high));
  if (extent > 0 && (extent < 1e-2 || extent >= 1e4)) {
    axis->SetNotation(vtkAxis::SCIENTIFIC_NOTATION);
    axis->SetPrecision(1);
  }
}

std::pair<double, double> dataRange(const Panel& panel, bool alongX) {
  double low = INFINITY, high = -INFINITY;
  for (const auto& s : panel.series)
    for (double v : alongX ? s.x : s.y)
      if (std::isfinite(v)) { low = std::min(low, v); high = std::max(high, v); }
  if (!std::isfinite(low)) return {0, 1};
  if (high - low <= 1e-300) { low -= 0.5 * std::max(std::abs(low), 1e-12); high += 0.5 * std::max(std::abs(high), 1e-12); }
  return {low, high};
}

void fillPanel(vtkChartXY* chart, const Panel& panel) {
  chart->SetTitle(panel.title);
  chart->GetTitleProperties()->SetFontSize(kPanelTitleFont);
  chart->GetTitleProperties()->BoldOn();
  styleAxis(chart->GetAxis(vtkAxis::BOTTOM), panel.xTitle);
  styleAxis(chart->GetAxis(vtkAxis::LEFT), panel.yTitle);

  for (const auto& s : panel.series) {
    if (s.x.size() != s.y.size()) throw std::logic_error("series '" + s.label + "': x and y differ in length");
    if (s.x.empty()) continue;
    auto table = vtkSmartPointer<vtkTable>::New();
    auto x = vtkSmartPointer<vtkDoubleArray>::New();
    auto y = vtkSmartPointer<vtkDoubleArray>::New();
    x->SetName("x");
    y->SetName(s.label.c_str());
    table->AddColumn(x);
    table->AddColumn(y);
    table->SetNumberOfRows(static_cast<vtkIdType>(s.x.size()));
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      x->SetValue(static_cast<vtkIdType>(i), s.x[i]);
      y->SetValue(static_cast<vtkIdType>(i), s.y[i]);
    }
    auto* plot = vtkPlotLine::SafeDownCast(chart->AddPlot(vtkChart::LINE));
    plot->SetInputData(table, 0, 1);
    plot->SetColor(s.colour[0], s.colour[1], s.colour[2], 255);
    plot->SetWidth(2.0f);
    plot->GetPen()->SetLineType(s.dashed ? vtkPen::DASH_LINE : vtkPen::SOLID_LINE);
    plot->SetMarkerStyle(s.markers ? vtkPlotPoints::CIRCLE : vtkPlotPoints::NONE);
    if (s.markers) plot->SetMarkerSize(7.0f);
    plot->SetPolyLine(!s.segments);
  }

  const auto [x0, x1] = panel.xRange.value_or(dataRange(panel, true));
  const auto [y0raw, y1raw] = panel.yRange.value_or(dataRange(panel, false));
  // A margin of 5 % around fitted data keeps curves off the frame.
  const double pad = panel.yRange ? 0.0 : 0.05 * (y1raw - y0raw);
  const double y0 = y0raw - pad, y1 = y1raw + pad;
  for (auto [id, low, high] : {std::tuple{vtkAxis::BOTTOM, x0, x1}, std::tuple{vtkAxis::LEFT, y0, y1}}) {
    vtkAxis* axis = chart->GetAxis(id);
    axis->SetBehavior(vtkAxis::FIXED);
    axis->SetRange(low, high);
    chooseNotation(axis, low, high);
  }
  if (!panel.yTicks.empty()) {
    auto positions = vtkSmartPointer<vtkDoubleArray>::New();
    auto labels = vtkSmartPointer<vtkStringArray>::New();
    for (const auto& [at, label] : panel.yTicks) {
      positions->InsertNextValue(at);
      labels->InsertNextValue(label);
    }
    chart->GetAxis(vtkAxis::LEFT)->SetCustomTickPositions(positions, labels);
  }
  chart->SetShowLegend(panel.legend);
  if (panel.legend) {
    chart->GetLegend()->SetLabelSize(kLegendFont);
    chart->GetLegend()->GetBrush()->SetColor(255, 255, 255, 230);
    chart->GetLegend()->SetHorizontalAlignment(vtkChartLegend::RIGHT);
    chart->GetLegend()->SetVerticalAlignment(panel.legendPlace == Panel::LegendPlace::TopRight      ? vtkChartLegend::TOP
                                             : panel.legendPlace == Panel::LegendPlace::CenterRight ? vtkChartLegend::CENTER
                                                                                                   : vtkChartLegend::BOTTOM);
  }
}

}  // namespace

ChartPage::ChartPage(std::string title, int rows, int columns)
    : title_(std::move(title)), rows_(rows), columns_(columns),
      panels_(static_cast<std::size_t>(rows * columns)) {
  if (rows < 1 || columns < 1) throw std::logic_error("a chart page needs at least one panel");
}

Panel& ChartPage::panel(int row, int column) {
  if (row < 0 || row >= rows_ || column < 0 || column >= columns_) throw std::logic_error("no such panel");
  return panels_[static_cast<std::size_t>(row * columns_ + column)];
}

void ChartPage::drawPng(const std::filesystem::path& png, int width, int height) const {
  OffscreenContext context(width, height);
  auto view = vtkSmartPointer<vtkContextView>::New();
  view->SetRenderWindow(context.window());
  view->GetRenderer()->SetBackground(1, 1, 1);

  // The grid below a title band; each panel keeps a margin for its axis labels and titles.
  const float titleBand = 56.0f;
  const float cellWidth = static_cast<float>(width) / static_cast<float>(columns_);
  const float cellHeight = (static_cast<float>(height) - titleBand) / static_cast<float>(rows_);
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < columns_; ++c) {
      auto chart = vtkSmartPointer<vtkChartXY>::New();
      chart->SetAutoSize(false);
      const float left = static_cast<float>(c) * cellWidth;
      const float bottom = static_cast<float>(rows_ - 1 - r) * cellHeight;
      chart->SetSize(vtkRectf(left, bottom, cellWidth, cellHeight));
      fillPanel(chart, panels_[static_cast<std::size_t>(r * columns_ + c)]);
      view->GetScene()->AddItem(chart);
    }

  auto title = vtkSmartPointer<vtkTextActor>::New();
  title->SetInput(title_.c_str());
  title->GetTextProperty()->SetFontSize(kTitleFont);
  title->GetTextProperty()->BoldOn();
  title->GetTextProperty()->SetColor(0, 0, 0);
  title->GetTextProperty()->SetJustificationToCentered();
  title->GetTextProperty()->SetVerticalJustificationToTop();
  title->SetDisplayPosition(width / 2, height - 14);
  view->GetRenderer()->AddActor2D(title);

  context.writePng(png);
}

void ChartPage::writeCsv(const std::filesystem::path& csv) const {
  AtomicFile file(csv);
  file.stream() << "panel,x_title,y_title,series,x,y\n";
  std::string line;
  for (const auto& panel : panels_)
    for (const auto& s : panel.series)
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        line.clear();
        for (const std::string* text : {&panel.title, &panel.xTitle, &panel.yTitle, &s.label}) {
          // Titles hold no commas or quotes by construction; quote them anyway for spreadsheets.
          line += '"';
          line += *text;
          line += "\",";
        }
        appendNumber(line, s.x[i]);
        line += ',';
        appendNumber(line, s.y[i]);
        line += '\n';
        file.stream() << line;
      }
  file.commit();
}

Rgb categoryColour(std::size_t index) {
  static const auto palette = [] {
    auto series = vtkSmartPointer<vtkColorSeries>::New();
    series->SetColorScheme(vtkColorSeries::BREWER_QUALITATIVE_SET1);
    std::vector<Rgb> colours;
    for (int i = 0; i < series->GetNumberOfColors(); ++i) {
      const vtkColor3ub c = series->GetColor(i);
      if (c[0] == 255 && c[1] == 255 && c[2] == 51) continue;  // Set1's yellow is unreadable on white
      colours.push_back({c[0], c[1], c[2]});
    }
    return colours;
  }();
  return palette[index % palette.size()];
}

}  // namespace fracviz::render
