// The output-size guard (docs/scenes.md, "Large outputs") counts the frames the event engine writes
// at every collision begin and end, not only the regular ones, so that a scene of many spheres that
// collide is refused before anything is written, however large output.every is.
#include "safety/Safety.hpp"

#include <catch2/catch.hpp>

using namespace safety;

namespace {

// 256 spheres on an 8 x 8 x 4 lattice, 0.1 mm apart, moving towards their neighbours in a closed
// box: they collide from the first steps on. output.every is as large as it gets, so that every
// frame but the first and the last is an event frame.
std::string crowdScene(double duration, bool events) {
  std::string particles;
  int id = 0;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (int k = 0; k < 4; ++k) {
        const double x = (i - 3.5) * 2.1e-3, y = (j - 3.5) * 2.1e-3, z = (k + 0.5) * 2.1e-3;
        const double vx = (i % 2 ? -0.3 : 0.3), vy = (j % 2 ? -0.2 : 0.2), vz = (k % 2 ? -0.1 : 0.1);
        particles += std::string(id ? ",\n" : "") + R"({"radius": 0.001, "density": 2500, "position": [)" +
                     std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) + R"(], "velocity": [)" +
                     std::to_string(vx) + ", " + std::to_string(vy) + ", " + std::to_string(vz) + "]}";
        ++id;
      }
  return R"({"name": "crowd", "time": {"step": 1e-06, "duration": )" + std::to_string(duration) + R"(},
  "laws": {"spheres": {"type": "linear", "k": 5000, "c": 0.05}},
  "particles": [)" + particles + R"(],
  "walls": [{"point": [0, 0, 0], "normal": [0, 0, 1]}, {"point": [0, 0, 0.0085], "normal": [0, 0, -1]},
            {"point": [-0.0085, 0, 0], "normal": [1, 0, 0]}, {"point": [0.0085, 0, 0], "normal": [-1, 0, 0]},
            {"point": [0, -0.0085, 0], "normal": [0, 1, 0]}, {"point": [0, 0.0085, 0], "normal": [0, -1, 0]}],
  "output": {"every": 2147483647, "events": )" + (events ? "true" : "false") + "}}";
}

}  // namespace

TEST_CASE("the output estimate counts event frames: a colliding crowd with output.every at its maximum is refused",
          "[safety][output-size]") {
  TempDir tmp;
  // One simulated second: a million steps. The estimate counts 512,000 event frames, 47 GB; the
  // regular frames are two. --until keeps the run short wherever one is let through.
  writeFile(tmp.path() / "events.json", crowdScene(1.0, true));
  writeFile(tmp.path() / "no_events.json", crowdScene(1.0, false));
  const fs::path out = tmp.path() / "out";

  const Outcome refused = fracviz({"events.json", "-q", "-o", out.string(), "--until", "0.0005"}, tmp.path());
  INFO("events: exit " << refused.exitCode << ", stderr: " << refused.err);
  CHECK(refused.exitCode == 2);
  CHECK(refused.err.find("the outputs would take about") != std::string::npos);
  CHECK(refused.err.find("at collision events") != std::string::npos);
  CHECK(refused.err.find("--large-output") != std::string::npos);
  CHECK_FALSE(fs::exists(out));  // nothing written

  SECTION("without event frames the same scene is let through") {
    const Outcome o = fracviz({"no_events.json", "-q", "-o", out.string(), "--until", "0.0005"}, tmp.path());
    INFO("no events: stderr: " << o.err);
    CHECK(o.exitCode == 0);
    CHECK(fs::exists(out / "base" / "timeseries.csv"));
  }
  SECTION("--large-output writes them anyway") {
    const Outcome o = fracviz({"events.json", "-q", "-o", out.string(), "--until", "0.0005", "--large-output"}, tmp.path());
    INFO("--large-output: stderr: " << o.err);
    CHECK(o.exitCode == 0);
    CHECK(fs::exists(out / "base" / "frames" / "particles_000002.vtp"));  // event frames were written
  }
}
