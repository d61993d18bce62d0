// No link is followed inside the output folder: a symbolic link found where fracviz writes or
// continues one of its files is refused, naming it, and what it points to is never truncated or
// written; likewise a FIFO or a device.
#include "safety/Safety.hpp"

#include <sys/sysmacros.h>

#include <catch2/catch.hpp>

using namespace safety;

namespace {

// A file outside the output folder, of 4 MB, that a followed link would truncate or overwrite.
fs::path preciousFile(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path file = dir / "precious.dat";
  std::string text;
  for (int k = 0; text.size() < 4'000'000; ++k) text += "line " + std::to_string(k) + " of the user's data\n";
  writeFile(file, text);
  return file;
}

}  // namespace

TEST_CASE("a restart refuses a symbolic link planted in the output folder and leaves what it points to alone",
          "[safety][links]") {
  TempDir tmp;
  writeFile(tmp.path() / "scene.json", pairScene("pair", 0.004));
  const fs::path out = tmp.path() / "out";
  const Outcome first = fracviz({"scene.json", "-q", "-o", out.string(), "--checkpoint-every", "0.001", "--until", "0.002"},
                                tmp.path());
  INFO("first run: " << first.err);
  REQUIRE(first.exitCode == 0);
  REQUIRE(fs::exists(out / "checkpoint.h5"));

  const fs::path user = tmp.path() / "user";
  const fs::path precious = preciousFile(user);
  const std::string content = slurp(precious);
  const auto before = fingerprint(user);

  // Files the restart creates anew, and files it continues (replaced by a link).
  const char* planted = GENERATE("checkpoint.h5.partial", "summary.json.partial", "base/scene.json.partial",
                                 "base/frames/particles.pvd.partial", "base/frames/contacts.pvd.partial",
                                 "base/run.h5.collisions.partial", "base/timeseries.csv", "base/collisions.csv");
  INFO("planted: " << planted);
  const fs::path link = out / planted;
  fs::remove(link);
  fs::create_symlink(precious, link);

  const Outcome restart = fracviz({"--restart", (out / "checkpoint.h5").string(), "-q"}, tmp.path());
  INFO("restart: exit " << restart.exitCode << ", stderr: " << restart.err);
  CHECK(restart.exitCode >= 1);
  CHECK(restart.exitCode < 128);
  CHECK(restart.err.find(link.filename().string()) != std::string::npos);
  CHECK(restart.err.find("symbolic link") != std::string::npos);
  CHECK(fingerprint(user) == before);
  CHECK(slurp(precious) == content);
  CHECK(fs::is_symlink(link));  // the user's link is not removed either
}

TEST_CASE("a restart leaves a link at a frame it writes again in place, and refuses it", "[safety][links]") {
  TempDir tmp;
  writeFile(tmp.path() / "scene.json", pairScene("pair", 0.004));
  const fs::path out = tmp.path() / "out", frames = out / "base" / "frames";
  REQUIRE(fracviz({"scene.json", "-q", "-o", out.string(), "--until", "0.002"}, tmp.path()).exitCode == 0);
  // The stopped run's last frame came after its checkpoint: the restart writes that frame again.
  std::size_t count = 0;
  for (const auto& entry : fs::directory_iterator(frames)) count += entry.path().filename().string().starts_with("particles_");
  REQUIRE(count > 1);
  char name[32];
  std::snprintf(name, sizeof name, "particles_%06zu.vtp", count - 1);
  const fs::path link = frames / name;
  REQUIRE(fs::is_regular_file(link));
  const fs::path precious = preciousFile(tmp.path() / "user");
  const std::string content = slurp(precious);
  fs::remove(link);
  fs::create_symlink(precious, link);
  const Outcome restart = fracviz({"--restart", (out / "checkpoint.h5").string(), "-q"}, tmp.path());
  INFO("restart: exit " << restart.exitCode << ", stderr: " << restart.err);
  CHECK(restart.exitCode == 1);
  CHECK(restart.err.find(name) != std::string::npos);
  CHECK(fs::is_symlink(link));
  CHECK(slurp(precious) == content);
}

TEST_CASE("a fresh run refuses a symbolic link planted where a frame will be written", "[safety][links]") {
  TempDir tmp;
  std::string scene = pairScene("pair", 0.03);  // 30,000 steps: the link is there long before frame 250
  writeFile(tmp.path() / "scene.json", scene);
  const fs::path user = tmp.path() / "user";
  const fs::path precious = preciousFile(user);
  const std::string content = slurp(precious);
  const fs::path out = tmp.path() / "out";
  const pid_t pid = start({"scene.json", "-q", "-o", out.string(), "--no-figures"}, tmp.path());
  const fs::path frames = out / "base" / "frames";
  const bool started = waitFor([&] { return fs::exists(frames / "particles_000001.vtp"); });
  const fs::path link = frames / "particles_000250.vtp.partial";
  if (started) {
    kill(pid, SIGSTOP);  // held while the link is planted, however busy the machine
    fs::create_symlink(precious, link);
    kill(pid, SIGCONT);
  }
  const int exitCode = waitExit(pid);
  REQUIRE(started);
  const std::string err = slurp(tmp.path() / "stderr.txt");
  INFO("exit " << exitCode << ", stderr: " << err);
  CHECK(exitCode == 1);
  CHECK(err.find("particles_000250.vtp.partial") != std::string::npos);
  CHECK(err.find("symbolic link") != std::string::npos);
  CHECK(slurp(precious) == content);
  CHECK(fs::is_symlink(link));
}

TEST_CASE("calibrate --csv writes regular files only and replaces only a CSV it wrote", "[safety][links][calibrate]") {
  TempDir tmp;
  const fs::path user = tmp.path() / "user";
  const fs::path precious = preciousFile(user);
  const std::string content = slurp(precious);

  SECTION("a symbolic link, a FIFO, a device or a directory is refused, naming it, and stays") {
    // The device is a twin of /dev/full made here (root only): a wrong fracviz replaces it, not /dev/full.
    const fs::path link = tmp.path() / "link.csv", fifo = tmp.path() / "fifo.csv", folder = tmp.path() / "folder",
                   device = tmp.path() / "full.csv";
    fs::create_symlink(precious, link);
    REQUIRE(mkfifo(fifo.c_str(), 0644) == 0);
    fs::create_directory(folder);
    std::vector<fs::path> targets{link, fifo, folder};
    if (mknod(device.c_str(), S_IFCHR | 0666, makedev(1, 7)) == 0)
      targets.push_back(device);
    else
      WARN("skipped the device: mknod needs root");
    for (const fs::path& target : targets) {
      const Outcome o = fracviz({"calibrate", "--csv", target.string()}, tmp.path());
      INFO(target << ": exit " << o.exitCode << ", stderr: " << o.err);
      CHECK(o.exitCode == 2);
      CHECK(o.err.find(target.string()) != std::string::npos);
      CHECK(o.out.empty());  // refused before anything is calibrated
      CHECK(!fs::exists(target.string() + ".partial"));
    }
    CHECK(fs::is_symlink(link));
    CHECK(fs::is_fifo(fifo));
    CHECK(fs::is_empty(folder));
    if (targets.size() == 4) CHECK(fs::is_character_file(device));
    CHECK(slurp(precious) == content);
  }

  SECTION("a file fracviz did not write is refused and kept; a CSV it wrote is replaced") {
    const fs::path notes = tmp.path() / "notes.csv";
    writeFile(notes, "my,own,table\n1,2,3\n");
    const Outcome refused = fracviz({"calibrate", "--csv", notes.string()}, tmp.path());
    INFO("stderr: " << refused.err);
    CHECK(refused.exitCode == 2);
    CHECK(refused.err.find(notes.string()) != std::string::npos);
    CHECK(refused.err.find("exists and was not written by fracviz calibrate") != std::string::npos);
    CHECK(slurp(notes) == "my,own,table\n1,2,3\n");

    const fs::path table = tmp.path() / "table.csv";
    REQUIRE(fracviz({"calibrate", "--csv", table.string()}, tmp.path()).exitCode == 0);
    const Outcome again = fracviz({"calibrate", "--restitution", "0.6", "--csv", table.string()}, tmp.path());
    INFO("stderr: " << again.err);
    CHECK(again.exitCode == 0);
    CHECK(slurp(table).rfind("law,coefficient,value,unit,collisional_time,restitution\n", 0) == 0);
    CHECK(fs::is_regular_file(table));
  }
}

TEST_CASE("figures are drawn through no symbolic link either", "[safety][links][figures]") {
  TempDir tmp;
  const fs::path user = tmp.path() / "user";
  const fs::path precious = preciousFile(user);
  const std::string content = slurp(precious);
  const fs::path out = tmp.path() / "out", scene = sourceDir / "scenes" / "two_particle.json";
  std::vector<std::string> run{scene.string(), "-q", "-o", out.string(), "--no-figures"};
  for (const char* v : {"table1_linear1", "table1_linear2", "table1_nonlinear", "table1_hysteretic", "table1_fractional"})
    run.insert(run.end(), {"--variant", v});
  REQUIRE(fracviz(run, tmp.path()).exitCode == 0);
  fs::create_directories(out / "figures");
  const fs::path link = out / "figures" / "fig4_laws.png.partial";
  fs::create_symlink(precious, link);

  const Outcome o = fracviz({scene.string(), "-o", out.string(), "--draw-only"}, tmp.path());
  INFO("exit " << o.exitCode << ", stdout: " << o.out << ", stderr: " << o.err);
  CHECK(o.exitCode == 1);
  CHECK((o.err + o.out).find("fig4_laws.png.partial") != std::string::npos);
  CHECK((o.err + o.out).find("symbolic link") != std::string::npos);
  CHECK(slurp(precious) == content);
  CHECK(fs::is_symlink(link));
  CHECK_FALSE(fs::exists(out / "figures" / "fig4_laws.png"));
}
