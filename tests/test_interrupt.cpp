// Stopping a run from outside: fracviz is started on a scene far too long to finish, given time to
// write some frames, then sent SIGINT or SIGTERM. It must exit with 130 / 143, leave every file
// readable and complete (no .partial), and say in run.h5 and summary.json that the run is incomplete.
#include "TempDir.hpp"

#include <catch2/catch.hpp>
#include <hdf5.h>
#include <nlohmann/json.hpp>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path sourceDir = FRACVIZ_SOURCE_DIR;

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// fracviz `args` as a child process, stdout and stderr into files, stdin from /dev/null.
pid_t start(const std::vector<std::string>& args, const fs::path& out, const fs::path& err) {
  std::vector<std::string> all{FRACVIZ_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string outName = out.string(), errName = err.string();
  const pid_t pid = fork();
  if (pid == 0) {  // only async-signal-safe calls until exec
    const int in = open("/dev/null", O_RDONLY);
    const int o = open(outName.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(errName.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || o < 0 || e < 0 || dup2(in, 0) < 0 || dup2(o, 1) < 0 || dup2(e, 2) < 0) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

std::size_t countFiles(const fs::path& dir, const std::string& prefix) {
  std::error_code ec;
  std::size_t n = 0;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    n += name.rfind(prefix, 0) == 0 && it->path().extension() == ".vtp";
  }
  return n;
}

// waitpid with a deadline; -1 if the child did not end in time (it is then killed).
int waitFor(pid_t pid, std::chrono::seconds limit, int& status) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline) {
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

}  // namespace

TEST_CASE("SIGINT or SIGTERM stops a run cleanly: valid files, marked incomplete", "[interrupt]") {
  for (const int signal : {SIGINT, SIGTERM}) {
    DYNAMIC_SECTION((signal == SIGINT ? "SIGINT" : "SIGTERM")) {
      TempDir tmp;
      // The test scene, made 100 s long: it cannot finish during the test.
      nlohmann::json scene = nlohmann::json::parse(slurp(sourceDir / "tests" / "scenes" / "box3d.json"));
      scene["time"]["duration"] = 100.0;
      const double duration = 100.0;
      const fs::path sceneFile = tmp.path() / "long.json";
      std::ofstream(sceneFile) << scene.dump();
      const fs::path out = tmp.path() / "out";
      const fs::path frames = out / "base" / "frames";

      const pid_t pid = start({sceneFile.string(), "-o", out.string()}, tmp.path() / "stdout.txt", tmp.path() / "stderr.txt");
      REQUIRE(pid > 0);
      // Let it write a few frames (and so pass the point where the signal handlers are installed).
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
      int status = 0;
      bool exitedEarly = false;
      while (countFiles(frames, "particles_") < 5 && std::chrono::steady_clock::now() < deadline) {
        if (waitpid(pid, &status, WNOHANG) == pid) {
          exitedEarly = true;
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      INFO("stderr: " << slurp(tmp.path() / "stderr.txt"));
      REQUIRE_FALSE(exitedEarly);
      REQUIRE(kill(pid, signal) == 0);
      REQUIRE(waitFor(pid, std::chrono::seconds(60), status) == 0);
      REQUIRE(WIFEXITED(status));
      CHECK(WEXITSTATUS(status) == (signal == SIGINT ? 130 : 143));
      CHECK(slurp(tmp.path() / "stderr.txt").find(signal == SIGINT ? "stopped by SIGINT" : "stopped by SIGTERM") !=
            std::string::npos);

      // Nothing half-written.
      for (const auto& e : fs::recursive_directory_iterator(out)) {
        INFO(e.path().string());
        CHECK(e.path().extension() != ".partial");
      }
      for (const char* name : {"timeseries.csv", "collisions.csv", "scene.json", "run.h5"})
        CHECK(fs::is_regular_file(out / "base" / name));

      // Every .vtp opens with VTK's reader.
      std::size_t particleFiles = 0;
      for (const auto& e : fs::directory_iterator(frames)) {
        if (e.path().extension() != ".vtp") continue;
        vtkNew<vtkXMLPolyDataReader> reader;
        reader->SetFileName(e.path().c_str());
        reader->Update();
        INFO(e.path().string());
        CHECK(reader->GetErrorCode() == 0);
        const bool particles = e.path().filename().string().rfind("particles_", 0) == 0;
        if (particles) {
          CHECK(reader->GetOutput()->GetNumberOfPoints() == 6);
          ++particleFiles;
        }
      }
      CHECK(particleFiles >= 5);

      // The collections are well-formed and list exactly the frames on disk, in time order.
      for (const char* stem : {"particles", "contacts"}) {
        vtkNew<vtkXMLDataParser> parser;
        parser->SetFileName((frames / (std::string(stem) + ".pvd")).c_str());
        REQUIRE(parser->Parse() == 1);
        vtkXMLDataElement* collection = parser->GetRootElement()->FindNestedElementWithName("Collection");
        REQUIRE(collection != nullptr);
        CHECK(static_cast<std::size_t>(collection->GetNumberOfNestedElements()) == particleFiles);
        double previous = -1;
        for (int k = 0; k < collection->GetNumberOfNestedElements(); ++k) {
          vtkXMLDataElement* d = collection->GetNestedElement(k);
          CHECK(fs::is_regular_file(frames / d->GetAttribute("file")));
          const double t = std::strtod(d->GetAttribute("timestep"), nullptr);
          CHECK(t >= previous);
          previous = t;
        }
      }

      // run.h5: a valid file, complete = 0, as far as it got.
      const hid_t file = H5Fopen((out / "base" / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      REQUIRE(file >= 0);
      int complete = -1;
      double reached = -1;
      const hid_t a = H5Aopen(file, "complete", H5P_DEFAULT);
      REQUIRE(H5Aread(a, H5T_NATIVE_INT, &complete) >= 0);
      H5Aclose(a);
      const hid_t b = H5Aopen(file, "time_reached", H5P_DEFAULT);
      REQUIRE(H5Aread(b, H5T_NATIVE_DOUBLE, &reached) >= 0);
      H5Aclose(b);
      CHECK(complete == 0);
      CHECK(reached > 0);
      CHECK(reached < duration);
      const hid_t time = H5Dopen2(file, "/frames/time", H5P_DEFAULT);
      const hid_t space = H5Dget_space(time);
      std::vector<double> times(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
      CHECK(times.size() == particleFiles);
      REQUIRE_FALSE(times.empty());
      REQUIRE(H5Dread(time, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, times.data()) >= 0);
      CHECK(times.back() == reached);  // the state where it stopped is the last frame
      H5Sclose(space);
      H5Dclose(time);
      H5Fclose(file);

      const nlohmann::json summary = nlohmann::json::parse(slurp(out / "summary.json"));
      CHECK(summary["complete"] == false);
      REQUIRE(summary["variants"].size() == 1);
      CHECK(summary["variants"][0]["complete"] == false);
      CHECK(summary["variants"][0]["time_reached"].get<double>() == reached);
    }
  }
}
