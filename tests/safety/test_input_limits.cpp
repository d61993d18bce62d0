// Hostile or broken scene input: a file too large to be a scene (or no end at all), bytes after a
// NUL, a number below the smallest double, a symbolic link loop, and a long output.trace. Each is
// refused with exit 2 and a message naming the file, the field and the value, quickly and without
// running out of memory.
#include "safety/Safety.hpp"

#include <catch2/catch.hpp>

#include <set>

using namespace safety;

namespace {
// pairScene() with its first "0.003" (particle 1's radius) replaced by `radius`.
std::string pairSceneWithRadius(const std::string& radius) {
  std::string text = pairScene();
  const std::size_t at = text.find("0.003");
  REQUIRE(at != std::string::npos);
  return text.replace(at, 5, radius);
}
}  // namespace

TEST_CASE("input: a scene file of 3 GB is refused before it is read, naming the file and the 256 MB cap",
          "[safety][input]") {
  TempDir tmp;
  const fs::path big = tmp.path() / "big.json";
  writeFile(big, pairScene());
  fs::resize_file(big, std::uintmax_t{3} << 30);  // sparse: no disk space taken
  const Outcome o = fracviz({big.string(), "-q", "-o", "out"}, tmp.path());
  INFO("stderr: " << o.err);
  CHECK(o.exitCode == 2);
  CHECK(o.err.find("big.json") != std::string::npos);
  CHECK(o.err.find("3221225472 bytes") != std::string::npos);
  CHECK(o.err.find("256 MB") != std::string::npos);
  CHECK_FALSE(fs::exists(tmp.path() / "out"));
}

TEST_CASE("input: /dev/zero as the scene is refused once 256 MB are read, not read until memory runs out",
          "[safety][input]") {
  TempDir tmp;
  const Outcome o = fracviz({"/dev/zero", "-q", "-o", "out"}, tmp.path());
  INFO("stderr: " << o.err);
  CHECK(o.exitCode == 2);
  CHECK(o.err.find("/dev/zero") != std::string::npos);
  CHECK(o.err.find("256 MB") != std::string::npos);
  CHECK(o.err.find("bad_alloc") == std::string::npos);
}

TEST_CASE("input: a document followed by a NUL byte and more is rejected, with where the NUL is", "[safety][input]") {
  TempDir tmp;
  const std::string scene = pairScene();
  writeFile(tmp.path() / "scene.json", scene + std::string(1, '\0') + "garbage {\"not\": json");
  const Outcome o = fracviz({"scene.json", "-q", "-o", "out"}, tmp.path());
  INFO("stderr: " << o.err);
  CHECK(o.exitCode == 2);
  CHECK(o.err.find("scene.json: malformed JSON: a NUL byte at byte " + std::to_string(scene.size())) != std::string::npos);
  CHECK_FALSE(fs::exists(tmp.path() / "out"));
}

TEST_CASE("input: 1e-400 is reported as written, and as below the smallest double, not as 'got 0'", "[safety][input]") {
  TempDir tmp;
  writeFile(tmp.path() / "scene.json", pairSceneWithRadius("1e-400"));
  const Outcome o = fracviz({"scene.json", "-q", "-o", "out"}, tmp.path());
  INFO("stderr: " << o.err);
  CHECK(o.exitCode == 2);
  CHECK(o.err.find("particles[0].radius: 1e-400") != std::string::npos);
  CHECK(o.err.find("underflows") != std::string::npos);
  CHECK(o.err.find("got 0") == std::string::npos);
  // A subnormal is a number, and the check says what it is.
  writeFile(tmp.path() / "scene.json", pairSceneWithRadius("-1e-310"));
  const Outcome negative = fracviz({"scene.json", "-q", "-o", "out"}, tmp.path());
  INFO("stderr: " << negative.err);
  CHECK(negative.exitCode == 2);
  CHECK(negative.err.find("particles[0].radius: must be > 0, got -1e-310") != std::string::npos);
}

TEST_CASE("input: a symbolic link loop as the scene path is reported as such, not as a missing file",
          "[safety][input]") {
  TempDir tmp;
  fs::create_symlink("b.json", tmp.path() / "a.json");
  fs::create_symlink("a.json", tmp.path() / "b.json");
  const Outcome o = fracviz({"a.json", "-q", "-o", "out"}, tmp.path());
  INFO("stderr: " << o.err);
  CHECK(o.exitCode == 2);
  CHECK(o.err.find("a.json: cannot be opened for reading: Too many levels of symbolic links") != std::string::npos);
  CHECK(o.err.find("no such file") == std::string::npos);
  // A missing file is still said plainly.
  const Outcome missing = fracviz({"missing.json", "-q"}, tmp.path());
  CHECK(missing.exitCode == 2);
  CHECK(missing.err.find("missing.json: no such file") != std::string::npos);
}

TEST_CASE("input: an output.trace of 20,000 pairs loads, and a repeated pair at its end is found and named with "
          "the earlier one",
          "[safety][input][trace]") {
  TempDir tmp;
  constexpr int spheres = 201;  // 20,100 pairs
  std::string particles, trace;
  for (int i = 0; i < spheres; ++i)
    particles += (i ? ",\n" : "") + std::string(R"({"id": )") + std::to_string(i + 1) +
                 R"(, "radius": 0.001, "mass": 1e-05, "position": [)" + std::to_string(0.01 * (i % 20)) + ", " +
                 std::to_string(0.01 * (i / 20)) + ", 0]}";
  int pairs = 0;
  for (int i = 1; i <= spheres && pairs < 20000; ++i)
    for (int j = i + 1; j <= spheres && pairs < 20000; ++j, ++pairs)
      trace += (pairs ? ", [" : "[") + std::to_string(i) + ", " + std::to_string(j) + "]";
  REQUIRE(pairs == 20000);
  auto scene = [&](const std::string& extra) {
    return R"({"name": "traced", "time": {"step": 1e-06, "duration": 0.001},
      "laws": {"spheres": {"type": "linear", "k": 5000, "c": 0.05}},
      "particles": [)" + particles + R"(],
      "output": {"every": 100, "trace": [)" + trace + extra + "]}}";
  };
  writeFile(tmp.path() / "scene.json", scene(""));
  const Outcome fine = fracviz({"scene.json", "--list-variants"}, tmp.path());
  INFO("stderr: " << fine.err);
  CHECK(fine.exitCode == 0);
  CHECK(fine.out.find("base") == 0);
  // Pair 8 of the list is [1, 9]; the same two particles the other way round, after all 20,000.
  writeFile(tmp.path() / "scene.json", scene(", [9, 1]"));
  const Outcome repeated = fracviz({"scene.json", "--list-variants"}, tmp.path());
  INFO("stderr: " << repeated.err);
  CHECK(repeated.exitCode == 2);
  CHECK(repeated.err.find("output.trace[20000]: repeats output.trace[7], got [9,1]") != std::string::npos);
}
