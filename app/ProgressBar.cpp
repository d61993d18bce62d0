#include "app/ProgressBar.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace fracviz {

namespace {
constexpr int barCells = 30;
constexpr auto interval = std::chrono::milliseconds(100);

// "0:07", "12:34", "3:02:11": whole seconds.
std::string duration(double seconds) {
  const long total = std::lround(std::max(0.0, seconds));
  char text[32];
  if (total >= 3600)
    std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", total / 3600, total / 60 % 60, total % 60);
  else
    std::snprintf(text, sizeof text, "%ld:%02ld", total / 60, total % 60);
  return text;
}
}  // namespace

bool ProgressBar::wanted(bool quiet) { return !quiet && isatty(STDERR_FILENO) == 1; }

std::string ProgressBar::line(double fraction, std::string_view label, double t, double elapsed) {
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int filled = static_cast<int>(fraction * barCells);
  std::string text = "[";
  text.append(static_cast<std::size_t>(filled), '#');
  text.append(static_cast<std::size_t>(barCells - filled), '.');
  char part[96];
  std::snprintf(part, sizeof part, "] %3d%%  ", static_cast<int>(fraction * 100.0));
  text += part;
  text += label;
  if (!std::isnan(t)) {
    std::snprintf(part, sizeof part, "  t = %.1e s", t);
    text += part;
  }
  text += "  " + duration(elapsed) + " elapsed";
  if (elapsed >= 1 && fraction >= 1e-3) text += ", about " + duration(elapsed * (1 - fraction) / fraction) + " left";
  return text;
}

void ProgressBar::update(double fraction, std::string_view label, double t) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (width_ != 0 && now - last_ < interval) return;
  last_ = now;
  const std::string text = line(fraction, label, t, std::chrono::duration<double>(now - start_).count());
  std::string drawn = "\r" + text;
  if (text.size() < width_) drawn.append(width_ - text.size(), ' ');  // cover a longer previous line
  width_ = text.size();
  std::fputs(drawn.c_str(), stderr);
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

}  // namespace fracviz
