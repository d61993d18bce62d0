#include "render/TimelineFigure.hpp"

#include "render/ChartPage.hpp"
#include "render/CollisionIntervals.hpp"

#include <algorithm>
#include <map>

namespace fracviz::render {

namespace {

struct Segment {
  std::string pair;
  double begin, end;
};

// A collision still going when the run ended is drawn to the end of the run.
std::vector<Segment> readSegments(const FigureVariant& variant) {
  std::vector<Segment> out;
  for (const CollisionInterval& c : readCollisionIntervals(variant))
    out.push_back({std::to_string(c.first) + (c.withWall ? "-w" : "-") + std::to_string(c.second), c.begin, c.end});
  return out;
}

}  // namespace

void drawTimeline(const FigureRequest& request) {
  std::vector<std::vector<Segment>> segments;
  for (const auto& v : request.variants) segments.push_back(readSegments(v));

  // Rows: the pairs in the order they first collide (over both variants), the first on top.
  std::vector<std::pair<double, std::string>> firstContact;
  for (const auto& list : segments)
    for (const auto& s : list) {
      auto known = std::find_if(firstContact.begin(), firstContact.end(), [&](const auto& p) { return p.second == s.pair; });
      if (known == firstContact.end()) firstContact.push_back({s.begin, s.pair});
      else known->first = std::min(known->first, s.begin);
    }
  std::stable_sort(firstContact.begin(), firstContact.end());
  std::map<std::string, double> row;
  const auto rows = static_cast<double>(firstContact.size());
  for (std::size_t i = 0; i < firstContact.size(); ++i) row[firstContact[i].second] = rows - static_cast<double>(i);

  ChartPage page("Fig. 8: collisional time of each pair (dashed: " + request.label(0) + ", solid: " + request.label(1) + ")", 1, 1);
  Panel& panel = page.panel(0, 0);
  panel.title = "collisions in progress";
  panel.xTitle = "time (s)";
  panel.yTitle = "pair";
  panel.yRange = {0.3, rows + 0.7};
  panel.xRange = {0.0, request.longestRun()};
  for (const auto& [pair, at] : row) panel.yTicks.push_back({at, pair});
  std::sort(panel.yTicks.begin(), panel.yTicks.end());
  // The two variants a little apart on each pair's row, so a segment of one never hides the other.
  const std::array<double, 2> offset{+0.12, -0.12};
  const std::array<Rgb, 2> colour{Rgb{55, 126, 184}, Rgb{228, 26, 28}};
  for (std::size_t v = 0; v < segments.size(); ++v) {
    Series s{request.label(v), {}, {}, colour[v], v == 0};
    s.segments = true;
    for (const auto& seg : segments[v]) {
      const double y = row[seg.pair] + offset[v];
      s.x.insert(s.x.end(), {seg.begin, seg.end});
      s.y.insert(s.y.end(), {y, y});
    }
    panel.series.push_back(std::move(s));
  }
  page.writeCsv(request.csv);
  page.drawPng(request.png, request.width, request.height);
}

}  // namespace fracviz::render
