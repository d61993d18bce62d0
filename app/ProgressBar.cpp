#include "app/ProgressBar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace fracviz {

namespace {
constexpr int barCells = 30;
constexpr auto interval = std::chrono::milliseconds(100);
}  // namespace

bool ProgressBar::wanted(bool quiet) { return !quiet && isatty(STDERR_FILENO) == 1; }

void ProgressBar::update(double fraction, std::string_view label, double t) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (width_ != 0 && now - last_ < interval) return;
  last_ = now;
  draw(fraction, label, t);
}

void ProgressBar::draw(double fraction, std::string_view label, double t) {
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int filled = static_cast<int>(fraction * barCells);
  std::string line = "\r[";
  line.append(static_cast<std::size_t>(filled), '#');
  line.append(static_cast<std::size_t>(barCells - filled), '.');
  char tail[96];
  std::snprintf(tail, sizeof tail, "] %3d%%  ", static_cast<int>(fraction * 100.0));
  line += tail;
  line += label;
  if (!std::isnan(t)) {
    std::snprintf(tail, sizeof tail, "  t = %.1e s", t);
    line += tail;
  }
  const std::size_t visible = line.size() - 1;
  if (visible < width_) line.append(width_ - visible, ' ');  // cover a longer previous line
  width_ = visible;
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
}

void ProgressBar::clear() {
  if (!enabled_ || width_ == 0) return;
  std::string blank = "\r";
  blank.append(width_, ' ');
  blank += '\r';
  std::fputs(blank.c_str(), stderr);
  std::fflush(stderr);
  width_ = 0;
}

void ProgressBar::finish(std::string_view label, double t) {
  if (!enabled_) return;
  draw(1.0, label, t);
  std::fputc('\n', stderr);
  std::fflush(stderr);
  width_ = 0;
}

}  // namespace fracviz
