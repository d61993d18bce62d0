#pragma once
// What every safety case needs: a scratch folder, fracviz run to its end or started in the
// background, small scenes that run in well under a second, and a fingerprint of a folder's tree so
// that "nothing was touched" is asserted, not assumed.
#include "RunFracviz.hpp"
#include "TempDir.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

namespace safety {

namespace fs = std::filesystem;
using fracviz_test::fracviz;
using fracviz_test::Outcome;
using fracviz_test::slurp;

inline const fs::path sourceDir = FRACVIZ_SOURCE_DIR;

inline void writeFile(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
}

// Two spheres head-on, linear law: 2,000 steps, one collision, about a tenth of a second.
inline std::string pairScene(const std::string& name = "pair", double duration = 0.002) {
  return R"({"name": ")" + name + R"(", "time": {"step": 1e-06, "duration": )" + std::to_string(duration) + R"(},
  "laws": {"spheres": {"type": "linear", "k": 5000, "c": 0.05}},
  "particles": [
    {"id": 1, "radius": 0.003, "mass": 1.4e-05, "position": [0, 0, 0], "velocity": [0.25, 0, 0]},
    {"id": 2, "radius": 0.003, "mass": 1.4e-05, "position": [0.0061, 0, 0], "velocity": [-0.25, 0, 0]}],
  "output": {"every": 100, "vtk": true}})";
}

// Every path below `dir` (relative, "/" after folders) with its size and, for links, the target:
// two equal fingerprints mean nothing was added, removed, resized or re-pointed.
inline std::map<std::string, std::string> fingerprint(const fs::path& dir) {
  std::map<std::string, std::string> tree;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    const fs::path relative = fs::relative(it->path(), dir);
    const fs::file_status status = it->symlink_status();
    if (fs::is_symlink(status))
      tree[relative.string()] = "-> " + fs::read_symlink(it->path()).string();
    else if (fs::is_directory(status))
      tree[relative.string() + "/"] = "dir";
    else
      tree[relative.string()] = std::to_string(fs::file_size(it->path())) + " bytes";
  }
  return tree;
}

// fracviz `args` as a child process in `cwd`: stdin from /dev/null, stderr into cwd/stderr.txt,
// stdout on `stdoutFd`, or into cwd/stdout.txt if it is -1. `defaultBrokenPipe`: SIGPIPE back to
// its default action, as a shell leaves it.
inline pid_t spawn(const std::vector<std::string>& args, const fs::path& cwd, int stdoutFd = -1,
                   bool defaultBrokenPipe = false) {
  std::vector<std::string> all{FRACVIZ_EXE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string dir = cwd.string();
  const pid_t pid = fork();
  if (pid == 0) {  // only async-signal-safe calls until exec
    if (defaultBrokenPipe) signal(SIGPIPE, SIG_DFL);
    if (chdir(dir.c_str()) != 0) _exit(126);
    const int in = open("/dev/null", O_RDONLY);
    const int o = stdoutFd >= 0 ? stdoutFd : open("stdout.txt", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open("stderr.txt", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || o < 0 || e < 0 || dup2(in, 0) < 0 || dup2(o, 1) < 0 || dup2(e, 2) < 0) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// fracviz `args` as a child process in `cwd`, stdout and stderr into files there, stdin from /dev/null.
inline pid_t start(const std::vector<std::string>& args, const fs::path& cwd) { return spawn(args, cwd); }

// The exit code of a child started above: its status, or 128 + the signal that ended it.
inline int waitExit(pid_t pid) {
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return -1;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

// The raw wait status of a child started above (WIFEXITED / WIFSIGNALED tell an exit from a kill).
inline int waitStatus(pid_t pid) {
  int status = 0;
  return waitpid(pid, &status, 0) == pid ? status : -1;
}

// fracviz `args` in `cwd` with its stdout on `stdoutFd` (stderr into cwd/stderr.txt), SIGPIPE back
// to its default as a shell leaves it; returns the raw wait status.
inline int runWithStdout(const std::vector<std::string>& args, const fs::path& cwd, int stdoutFd) {
  return waitStatus(spawn(args, cwd, stdoutFd, true));
}

// Every file below `dir` whose name ends in .partial.
inline std::vector<std::string> partialFiles(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& [path, what] : fingerprint(dir))
    if (path.size() > 8 && path.ends_with(".partial")) found.push_back(path);
  return found;
}

// Polls until `ready` holds or `seconds` pass; returns whether it held.
template <class Ready>
bool waitFor(Ready ready, double seconds = 60) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return ready();
}

// The raw wait status of `pid` if it ends within `seconds`; else it is killed (SIGKILL), reaped,
// and -1 returned, so that a case that hangs fails instead of holding up the suite.
inline int waitStatusWithin(pid_t pid, double seconds) {
  int status = 0;
  if (waitFor([&] { return waitpid(pid, &status, WNOHANG) == pid; }, seconds)) return status;
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

// A tmpfs of `bytes` on a fresh folder, unmounted at the end, to fill a disk. Mounting needs root
// (and a system that allows it): without, skipReason says why and the case skips.
class SmallDisk {
 public:
  explicit SmallDisk(std::uintmax_t bytes) : path_(scratch_.path() / "disk") {
    fs::create_directory(path_);
    if (geteuid() != 0) {
      skipReason = "skipped: not root, so no tmpfs can be mounted for a full disk";
      return;
    }
    const std::string options = "size=" + std::to_string(bytes);
    if (mount("tmpfs", path_.c_str(), "tmpfs", 0, options.c_str()) != 0) {
      skipReason = std::string("skipped: mount -t tmpfs failed: ") + std::strerror(errno);
      return;
    }
    mounted_ = true;
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;
  ~SmallDisk() {
    if (mounted_) umount2(path_.c_str(), MNT_DETACH);
  }
  const fs::path& path() const { return path_; }
  std::string skipReason;  // empty: mounted

 private:
  TempDir scratch_;
  fs::path path_;
  bool mounted_ = false;
};

// A file of `bytes` bytes (written, so that a tmpfs holds them).
inline void fillFile(const fs::path& file, std::uintmax_t bytes) { writeFile(file, std::string(bytes, 'x')); }

}  // namespace safety
