#include "app/OutputDirectory.hpp"

#include <fstream>

namespace fracviz {

namespace fs = std::filesystem;

namespace {

std::string named(const fs::path& dir) { return "output directory " + dir.string(); }

// `inner` is `outer` or lies below it (both made absolute and canonical where they exist).
bool within(const fs::path& inner, const fs::path& outer) {
  std::error_code ea, eb;
  const fs::path a = fs::weakly_canonical(inner, ea), b = fs::weakly_canonical(outer, eb);
  if (ea || eb) return false;
  auto ai = a.begin();
  for (auto bi = b.begin(); bi != b.end(); ++bi, ++ai)
    if (ai == a.end() || *ai != *bi) return false;
  return true;
}

void clear(const fs::path& dir, const fs::path& sceneFile) {
  std::error_code ec;
  if (within(fs::current_path(ec), dir))
    throw OutputDirectoryError("--force: refusing to clear " + named(dir) + ": it holds the current directory", true);
  if (within(sceneFile, dir))
    throw OutputDirectoryError("--force: refusing to clear " + named(dir) + ": it holds the scene file " +
                                   sceneFile.string(),
                               true);
  for (const fs::directory_entry& entry : fs::directory_iterator(dir, ec)) {
    fs::remove_all(entry.path(), ec);
    if (ec) throw OutputDirectoryError("cannot clear " + named(dir) + ": " + entry.path().string() + ": " + ec.message(), false);
  }
  if (ec) throw OutputDirectoryError("cannot clear " + named(dir) + ": " + ec.message(), false);
}

}  // namespace

void prepareOutputDirectory(const fs::path& dir, bool force, const fs::path& sceneFile) {
  std::error_code ec;
  const fs::file_status status = fs::status(dir, ec);
  if (fs::exists(status)) {
    if (!fs::is_directory(status)) throw OutputDirectoryError(named(dir) + " exists and is not a directory", false);
    const bool empty = fs::is_empty(dir, ec);
    if (ec) throw OutputDirectoryError("cannot read " + named(dir) + ": " + ec.message(), false);
    if (!empty) {
      if (!force)
        throw OutputDirectoryError(named(dir) + " is not empty; use --force to replace its content", true);
      clear(dir, sceneFile);
    }
  }
  fs::create_directories(dir, ec);
  if (ec) throw OutputDirectoryError("cannot create " + named(dir) + ": " + ec.message(), false);
  const fs::path probe = dir / ".fracviz-write-test";
  bool written = false;
  {
    std::ofstream out(probe, std::ios::binary | std::ios::trunc);
    written = static_cast<bool>(out << "test\n") && static_cast<bool>(out.flush());
  }
  fs::remove(probe, ec);
  if (!written) throw OutputDirectoryError(named(dir) + " is not writable", false);
}

}  // namespace fracviz
