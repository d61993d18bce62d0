#include "render/RunPlots.hpp"

#include "render/ChartPage.hpp"
#include "render/CollisionIntervals.hpp"
#include "results/FrameEnergies.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace fracviz::render {

namespace {

const std::string kTime = "time (s)";

Vec3 gravityOf(const FigureVariant& v) {
  if (!v.resolved.contains("gravity")) return Vec3::Zero();
  const auto g = v.resolved.at("gravity").get<std::array<double, 3>>();
  return Vec3(g[0], g[1], g[2]);
}

// Panel `column` of the page's one row: `title`, time on x up to `end`, `yTitle` on y.
Panel& timePanel(ChartPage& page, int column, std::string title, std::string yTitle, double end) {
  Panel& panel = page.panel(0, column);
  panel.title = std::move(title);
  panel.xTitle = kTime;
  panel.yTitle = std::move(yTitle);
  panel.xRange = std::pair{0.0, end};
  return panel;
}

// The number of intervals in progress as a step function from 0 to `until`: a point before and
// after every instant where the count changes (a begin and an end at one instant are one step).
Series inProgress(const std::vector<CollisionInterval>& intervals, bool wallsOnly, double until, Series s) {
  std::vector<std::pair<double, int>> changes;
  for (const CollisionInterval& c : intervals)
    if (!wallsOnly || c.withWall) {
      changes.push_back({c.begin, +1});
      if (c.end < until) changes.push_back({c.end, -1});
    }
  std::sort(changes.begin(), changes.end());
  int count = 0;
  s.x.push_back(0.0);
  s.y.push_back(0.0);
  for (std::size_t k = 0; k < changes.size();) {
    const double t = changes[k].first;
    int next = count;
    for (; k < changes.size() && changes[k].first == t; ++k) next += changes[k].second;
    if (next == count) continue;
    s.x.insert(s.x.end(), {t, t});
    s.y.insert(s.y.end(), {static_cast<double>(count), static_cast<double>(next)});
    count = next;
  }
  s.x.push_back(until);
  s.y.push_back(count);
  return s;
}

}  // namespace

void drawEnergy(const FigureRequest& request) {
  ChartPage page("Energy against time", 1, 2);
  const double end = request.longestRun();
  Panel& kinetic = timePanel(page, 0, "kinetic energy (solid: total, dashed: rotational)", "energy (J)", end);
  Panel& change = timePanel(page, 1, "kinetic + gravitational energy, change since t = 0", "energy (J)", end);
  change.legendPlace = Panel::LegendPlace::BottomRight;
  for (std::size_t v = 0; v < request.variants.size(); ++v) {
    const FigureVariant& variant = request.variants[v];
    const FrameEnergies e = readFrameEnergies(variant.directory / "run.h5", gravityOf(variant));
    Series total{request.label(v) + " total", e.time, {}, categoryColour(v)};
    Series rotational{request.label(v) + " rotational", e.time, e.rotational, categoryColour(v), true};
    Series mechanical{request.label(v), e.time, {}, categoryColour(v)};
    for (std::size_t k = 0; k < e.time.size(); ++k) {
      total.y.push_back(e.translational[k] + e.rotational[k]);
      mechanical.y.push_back(total.y[k] + e.potential[k] - (total.y[0] + e.potential[0]));
    }
    kinetic.series.push_back(std::move(total));
    kinetic.series.push_back(std::move(rotational));
    change.series.push_back(std::move(mechanical));
  }
  page.writeCsv(request.csv);
  page.drawPng(request.png, request.width, request.height);
}

void drawContacts(const FigureRequest& request) {
  ChartPage page("Collisions in progress against time (solid: all, dashed: with a wall)", 1, 1);
  Panel& panel = timePanel(page, 0, "collisions in progress", "collisions", request.longestRun());
  for (std::size_t v = 0; v < request.variants.size(); ++v) {
    const auto intervals = readCollisionIntervals(request.variants[v]);
    const double until = request.variants[v].duration();
    panel.series.push_back(inProgress(intervals, false, until, Series{request.label(v), {}, {}, categoryColour(v)}));
    panel.series.push_back(
        inProgress(intervals, true, until, Series{request.label(v) + " with walls", {}, {}, categoryColour(v), true}));
  }
  page.writeCsv(request.csv);
  page.drawPng(request.png, request.width, request.height);
}

void drawCollisionRate(const FigureRequest& request) {
  ChartPage page("Collision rate against time (solid: begun, dashed: ended)", 1, 1);
  Panel& panel = timePanel(page, 0, "collisions per second, " + std::to_string(collisionRateBins) + " bins over each run",
                           "rate (1/s)", request.longestRun());
  for (std::size_t v = 0; v < request.variants.size(); ++v) {
    const double duration = request.variants[v].duration();
    const double width = duration / static_cast<double>(collisionRateBins);
    // The last bin is closed: a collision begun or ended at the run's very end counts in it.
    const auto binOf = [&](double t) {
      return static_cast<std::size_t>(std::clamp(std::floor(t / width), 0.0, double(collisionRateBins - 1)));
    };
    std::vector<std::size_t> begun(collisionRateBins, 0), ended(collisionRateBins, 0);
    for (const CollisionInterval& c : readCollisionIntervals(request.variants[v])) {
      ++begun[binOf(c.begin)];
      if (c.finished) ++ended[binOf(c.end)];
    }
    // Each histogram's outline: a bin's rate from its start to its end.
    const auto outline = [&](const std::vector<std::size_t>& counts, Series s) {
      for (std::size_t b = 0; b < collisionRateBins; ++b) {
        const double rate = static_cast<double>(counts[b]) / width;
        s.x.insert(s.x.end(), {static_cast<double>(b) * width, static_cast<double>(b + 1) * width});
        s.y.insert(s.y.end(), {rate, rate});
      }
      return s;
    };
    panel.series.push_back(outline(begun, Series{request.label(v) + " begun", {}, {}, categoryColour(v)}));
    panel.series.push_back(outline(ended, Series{request.label(v) + " ended", {}, {}, categoryColour(v), true}));
  }
  page.writeCsv(request.csv);
  page.drawPng(request.png, request.width, request.height);
}

}  // namespace fracviz::render
