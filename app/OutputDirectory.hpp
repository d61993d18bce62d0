#pragma once
// The output directory, made ready before a run starts (docs/scenes.md, "Running"): absent or
// empty, or non-empty with --force, in which case its content is removed first; then it is created
// and a file is written in it as a test, so a directory that cannot be used fails before any step.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace fracviz {

class OutputDirectoryError : public std::runtime_error {
 public:
  OutputDirectoryError(const std::string& message, bool badInput) : std::runtime_error(message), badInput_(badInput) {}
  // True: the command line asked for something refused (exit 2); false: the system failed (exit 1).
  bool badInput() const { return badInput_; }

 private:
  bool badInput_;
};

// `dir` non-empty without `force`: bad input. With `force`, its content is removed, except when
// `dir` is the current directory or one of its parents, or holds `sceneFile` (bad input: refused).
// Cannot be created, read, cleared or written: a runtime error.
void prepareOutputDirectory(const std::filesystem::path& dir, bool force, const std::filesystem::path& sceneFile);

}  // namespace fracviz
