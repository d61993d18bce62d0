// The progress bar: elapsed and remaining time on its line, and nothing of it left on the terminal
// once the run has printed its summary.
#include "RunFracviz.hpp"
#include "TempDir.hpp"
#include "app/ProgressBar.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

using fracviz::ProgressBar;

TEST_CASE("the progress line gives the elapsed time and, once it means something, the time left", "[cli][progress]") {
  CHECK(ProgressBar::line(0.5, "variant a=0.3", 1.2e-4, 10) ==
        "[###############...............]  50%  variant a=0.3  t = 1.2e-04 s  0:10 elapsed, about 0:10 left");
  CHECK(ProgressBar::line(0.25, "column study", std::nan(""), 3600) ==
        "[#######.......................]  25%  column study  1:00:00 elapsed, about 3:00:00 left");
  // Too early to say: less than a second gone, or less than a thousandth done.
  CHECK(ProgressBar::line(0.5, "variant base", std::nan(""), 0.4) ==
        "[###############...............]  50%  variant base  0:00 elapsed");
  CHECK(ProgressBar::line(1e-4, "variant base", std::nan(""), 30) ==
        "[..............................]   0%  variant base  0:30 elapsed");
  CHECK(ProgressBar::line(1.5, "variant base", std::nan(""), 75) ==
        "[##############################] 100%  variant base  1:15 elapsed, about 0:00 left");
}

TEST_CASE("on a terminal the bar is drawn and erased: no stale line after the summary", "[cli][progress]") {
  if (std::system("command -v script >/dev/null 2>&1") != 0) {
    WARN("skipped: script (util-linux), which gives fracviz a terminal, is not installed");
    return;
  }
  TempDir tmp;
  std::ofstream(tmp.path() / "pair.json") << R"({"name": "pair", "time": {"step": 1e-06, "duration": 0.2},
  "laws": {"spheres": {"type": "linear", "k": 5000, "c": 0.05}},
  "particles": [
    {"id": 1, "radius": 0.003, "mass": 1.4e-05, "position": [0, 0, 0], "velocity": [0.25, 0, 0]},
    {"id": 2, "radius": 0.003, "mass": 1.4e-05, "position": [0.0061, 0, 0], "velocity": [-0.25, 0, 0]}],
  "output": {"every": 100000, "vtk": false, "hdf5": false}})";
  const std::string command = "cd " + fracviz_test::quoted(tmp.path().string()) + " && script -qec " +
                              fracviz_test::quoted(std::string(FRACVIZ_EXE) + " pair.json -o out") +
                              " /dev/null > terminal.txt 2>&1";
  REQUIRE(std::system(command.c_str()) == 0);
  const std::string screen = fracviz_test::slurp(tmp.path() / "terminal.txt");
  INFO("terminal: " << screen);
  const std::size_t summary = screen.find("base: 1 collision"), done = screen.find("results in out");
  REQUIRE(summary != std::string::npos);
  REQUIRE(done != std::string::npos);
  const std::size_t bar = screen.rfind('%', summary);
  REQUIRE(bar != std::string::npos);                          // drawn before the summary
  CHECK(screen.find(" elapsed") < summary);                   // with its times
  CHECK(screen.find('%', summary) == std::string::npos);      // and never after it
  const std::size_t erased = screen.rfind("\r ", summary);    // blanked before the summary
  CHECK(erased != std::string::npos);
  CHECK(erased > bar);
}
