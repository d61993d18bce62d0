// --force and the output folder: fracviz clears only a folder it wrote itself, and only the files
// of its own layout, and never a folder that holds the user's place (/, home, the current
// directory or its parents, the scene's folder).
#include "safety/Safety.hpp"

#include <catch2/catch.hpp>

using namespace safety;

TEST_CASE("a folder fracviz did not write is refused by --force, its content named, nothing touched",
          "[safety][force]") {
  TempDir tmp;
  writeFile(tmp.path() / "scene.json", pairScene());
  const fs::path precious = tmp.path() / "thesis";
  fs::create_directories(precious / ".ssh");
  fs::create_directories(precious / "docs");
  writeFile(precious / ".ssh" / "id", "private key\n");
  writeFile(precious / "docs" / "thesis.tex", "\\begin{document}\n");
  const auto before = fingerprint(precious);
  const fs::path elsewhere = tmp.path() / "elsewhere";
  fs::create_directory(elsewhere);
  const Outcome o = fracviz({(tmp.path() / "scene.json").string(), "-q", "-o", precious.string(), "--force"}, elsewhere);
  INFO("stderr: " << o.err);
  CHECK(o.exitCode == 2);
  CHECK(o.err.find("fracviz did not write") != std::string::npos);
  CHECK(o.err.find(".ssh") != std::string::npos);
  CHECK(fingerprint(precious) == before);
}
