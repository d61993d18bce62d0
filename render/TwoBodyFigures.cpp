#include "render/TwoBodyFigures.hpp"

#include "render/ChartPage.hpp"
#include "render/PairTrace.hpp"

#include <algorithm>
#include <array>
#include <string>

namespace fracviz::render {

namespace {

const std::string kTime = "time (s)", kOverlap = "overlap (m)", kVelocity = "relative normal velocity (m/s)",
                  kForce = "normal force (N)";

struct Curve {
  std::string label;
  PairTrace trace;
};

// The conversion degree a of a fractional-law variant (validated by the scene loader).
double conversionDegree(const FigureVariant& v) { return v.resolved.at("laws").at("spheres").at("a").get<double>(); }

// Fig. 2 and 3 columns: a < 0, 0 <= a <= 1, a > 1.
int groupOf(double a) { return a < 0 ? 0 : (a <= 1 ? 1 : 2); }
const std::array<std::string, 3> kGroupTitles{"a < 0", "0 <= a <= 1", "a > 1"};

std::array<std::vector<Curve>, 3> groupedCurves(const FigureRequest& request) {
  std::vector<std::pair<double, Curve>> all;
  for (std::size_t i = 0; i < request.variants.size(); ++i)
    all.push_back({conversionDegree(request.variants[i]), Curve{request.label(i), readPairTrace(request.variants[i])}});
  std::stable_sort(all.begin(), all.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::array<std::vector<Curve>, 3> groups;
  for (auto& [a, curve] : all) groups[static_cast<std::size_t>(groupOf(a))].push_back(std::move(curve));
  return groups;
}

// Frames up to `until` (the curves end where the picture ends, so the CSV holds what is drawn).
Series timeSeries(const Curve& c, const std::vector<double>& values, double until, std::size_t colour) {
  Series s{c.label, {}, {}, categoryColour(colour)};
  for (std::size_t i = 0; i < c.trace.time.size() && c.trace.time[i] <= until; ++i) {
    s.x.push_back(c.trace.time[i]);
    s.y.push_back(values[i]);
  }
  return s;
}

// The time the panels of a column end: a quarter past the last contact of its curves, so the
// rebound shows; never past the runs.
double windowEnd(const std::vector<Curve>& curves) {
  double contact = 0, end = 0;
  for (const Curve& c : curves) {
    contact = std::max(contact, c.trace.lastContact());
    end = std::max(end, c.trace.time.back());
  }
  return std::min(end, 1.25 * contact);
}

// The overlap axis spans the overlaps in collision (and zero): the growing gap after a rebound
// would otherwise flatten the collisions into the axis. The chart clips what lies outside.
std::pair<double, double> overlapRange(const std::vector<Curve>& curves) {
  double low = 0, high = 0;
  for (const Curve& c : curves)
    for (std::size_t i = 0; i < c.trace.time.size(); ++i)
      if (c.trace.inCollision[i]) {
        low = std::min(low, c.trace.overlap[i]);
        high = std::max(high, c.trace.overlap[i]);
      }
  const double pad = 0.08 * (high - low);
  return {low - pad, high + pad};
}

// One quantity (0 overlap, 1 relative velocity, 2 force) of every curve against time, to `until`.
void fillTimePanel(Panel& panel, const std::vector<Curve>& curves, int quantity, double until) {
  const std::array<std::string, 3> yTitles{kOverlap, kVelocity, kForce};
  panel.xTitle = kTime;
  panel.yTitle = yTitles[static_cast<std::size_t>(quantity)];
  panel.xRange = {0.0, until};
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const PairTrace& t = curves[k].trace;
    const auto& values = quantity == 0 ? t.overlap : (quantity == 1 ? t.velocity : t.force);
    panel.series.push_back(timeSeries(curves[k], values, until, k));
  }
  if (quantity == 0) panel.yRange = overlapRange(curves);
}

void write(const ChartPage& page, const FigureRequest& request) {
  page.writeCsv(request.csv);
  page.drawPng(request.png, request.width, request.height);
}

}  // namespace

void drawFractionalAlpha(const FigureRequest& request) {
  const auto groups = groupedCurves(request);
  int columns = 0;
  for (const auto& g : groups) columns += g.empty() ? 0 : 1;
  ChartPage page("Fig. 2: fractional law, two-body collision, by conversion degree a", 3, columns);
  int column = 0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].empty()) continue;
    const double until = windowEnd(groups[g]);
    for (int row = 0; row < 3; ++row) {
      Panel& panel = page.panel(row, column);
      panel.title = row == 0 ? kGroupTitles[g] : "";
      fillTimePanel(panel, groups[g], row, until);
    }
    ++column;
  }
  write(page, request);
}

void drawMaps(const FigureRequest& request) {
  const auto groups = groupedCurves(request);
  int columns = 0;
  for (const auto& g : groups) columns += g.empty() ? 0 : 1;
  ChartPage page("Fig. 3: fractional law, phase maps during the collision, by conversion degree a", 3, columns);
  // Rows: velocity vs overlap, force vs overlap, force vs velocity; only the frames in collision.
  struct Map { const char* x; const char* y; };
  const std::array<Map, 3> maps{Map{"overlap", "velocity"}, Map{"overlap", "force"}, Map{"velocity", "force"}};
  const auto values = [](const PairTrace& t, const std::string& q) -> const std::vector<double>& {
    return q == "overlap" ? t.overlap : (q == "velocity" ? t.velocity : t.force);
  };
  const auto title = [](const std::string& q) { return q == "overlap" ? kOverlap : (q == "velocity" ? kVelocity : kForce); };
  int column = 0;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].empty()) continue;
    for (int row = 0; row < 3; ++row) {
      const Map& m = maps[static_cast<std::size_t>(row)];
      Panel& panel = page.panel(row, column);
      panel.title = row == 0 ? kGroupTitles[g] : "";
      panel.xTitle = title(m.x);
      panel.yTitle = title(m.y);
      for (std::size_t k = 0; k < groups[g].size(); ++k) {
        const PairTrace& t = groups[g][k].trace;
        Series s{groups[g][k].label, {}, {}, categoryColour(k)};
        for (std::size_t i = 0; i < t.time.size(); ++i)
          if (t.inCollision[i]) {
            s.x.push_back(values(t, m.x)[i]);
            s.y.push_back(values(t, m.y)[i]);
          }
        panel.series.push_back(std::move(s));
      }
    }
    ++column;
  }
  write(page, request);
}

void drawLaws(const FigureRequest& request) {
  std::vector<Curve> curves;
  for (std::size_t i = 0; i < request.variants.size(); ++i)
    curves.push_back(Curve{request.label(i), readPairTrace(request.variants[i])});
  ChartPage page("Fig. 4: two-body collision, the five laws of Table 1", 1, 3);
  const double until = windowEnd(curves);
  const std::array<std::string, 3> titles{"overlap", "relative velocity", "force"};
  for (int column = 0; column < 3; ++column) {
    Panel& panel = page.panel(0, column);
    panel.title = titles[static_cast<std::size_t>(column)];
    fillTimePanel(panel, curves, column, until);
  }
  write(page, request);
}

}  // namespace fracviz::render
