#pragma once
// A one-line progress bar on stderr:
//   `\r[#####.....]  42%  variant a=0.3  t = 1.2e-04 s  0:12 elapsed, about 0:17 left`.
// Drawn only when enabled (stderr is a terminal and not --quiet), redrawn at most ~10 times a
// second, and erased once the work is done, so that no stale line follows what is printed after.
#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>

namespace fracviz {

class ProgressBar {
 public:
  // True when a bar should be drawn: stderr is a terminal and the user did not ask for quiet.
  static bool wanted(bool quiet);

  // The line drawn for `fraction` of the whole job done after `elapsed` seconds, without the
  // leading carriage return. The time left is the elapsed time scaled by what remains, said once
  // a second has passed and a thousandth of the job is done (before that it would be noise).
  static std::string line(double fraction, std::string_view label, double t, double elapsed);

  explicit ProgressBar(bool enabled) : enabled_(enabled), start_(std::chrono::steady_clock::now()) {}
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;
  ~ProgressBar() { clear(); }

  // fraction in [0, 1] of the whole job; `label` names what runs ("variant a=0.3"); t is its
  // simulated time (NaN: not shown).
  void update(double fraction, std::string_view label, double t);
  // Erase the bar so other output can be printed on a clean line; the next update redraws it.
  void clear();

 private:
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
  std::size_t width_ = 0;  // characters on the line now (0: nothing drawn)
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace fracviz
