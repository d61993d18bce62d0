#include "render/FrameMovie.hpp"

#include "render/FrameScene.hpp"
#include "results/AtomicFile.hpp"
#include "results/OwnFile.hpp"

#include <vtkImageData.h>
#include <vtkOggTheoraWriter.h>
#include <vtkSmartPointer.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fracviz::render {

std::vector<std::size_t> uniformTimeFrames(const std::vector<double>& times, std::size_t count) {
  std::vector<std::size_t> shown;
  if (times.empty() || count == 0) return shown;
  const double first = times.front(), last = times.back();
  for (std::size_t k = 0; k < count; ++k) {
    const double t = count == 1 ? first : first + (last - first) * static_cast<double>(k) / static_cast<double>(count - 1);
    const auto after = std::lower_bound(times.begin(), times.end(), t);  // the first frame at or after t
    auto index = static_cast<std::size_t>(after - times.begin());
    if (index == times.size() || (index > 0 && t - times[index - 1] <= times[index] - t)) {
      --index;
      while (index > 0 && times[index - 1] == times[index]) --index;  // the first of frames at one time
    }
    shown.push_back(index);
  }
  return shown;
}

namespace {

// The movie's file, created by fracviz (never through a link) and handed to VTK, which opens a file
// by name, as this process's descriptor: /proc/self/fd/N is the file created, whatever the name
// holds by the time VTK opens it.
class MovieFile {
 public:
  explicit MovieFile(const std::filesystem::path& target)
      : target_(target), temporary_(temporaryPath(target)), fd_(createOwnFile(temporary_)) {}
  ~MovieFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) removeOwnFile(temporary_);
  }
  MovieFile(const MovieFile&) = delete;
  MovieFile& operator=(const MovieFile&) = delete;

  std::string name() const { return "/proc/self/fd/" + std::to_string(fd_); }
  void commit() {
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) throw std::runtime_error("cannot write " + target_.string() + ": close failed");
    commitTemporary(target_);
    committed_ = true;
  }

 private:
  std::filesystem::path target_, temporary_;
  int fd_;
  bool committed_ = false;
};

}  // namespace

std::size_t renderMovie(const std::filesystem::path& variantDirectory, const MovieOptions& options) {
  FrameScene scene(variantDirectory, options.width, options.height);
  std::vector<double> times;
  for (const auto& frame : scene.frames()) times.push_back(frame.time);
  const std::size_t count = options.pictures > 0 ? options.pictures : std::min(defaultMovieFrames, times.size());
  const std::vector<std::size_t> shown = uniformTimeFrames(times, count);

  const auto target = variantDirectory / "movie.ogv";
  MovieFile file(target);
  auto writer = vtkSmartPointer<vtkOggTheoraWriter>::New();
  writer->SetFileName(file.name().c_str());
  writer->SetRate(options.rate);
  writer->SetQuality(2);  // the best: spheres' edges and the labels stay sharp
  const auto failed = [&](const char* stage) {
    return std::runtime_error("cannot write " + target.string() + ": vtkOggTheoraWriter failed to " + stage + " (" +
                              vtkGenericMovieWriter::GetStringFromErrorCode(writer->GetError()) + ")");
  };
  for (std::size_t k = 0; k < shown.size(); ++k) {
    scene.show(shown[k]);
    vtkSmartPointer<vtkImageData> picture = scene.context().capture();
    writer->SetInputData(picture);
    if (k == 0) {
      writer->Start();
      if (writer->GetError()) throw failed("start");
    }
    writer->Write();
    if (writer->GetError()) throw failed("write a picture");
    if (options.progress) options.progress(k + 1, shown.size());
  }
  writer->End();
  if (writer->GetError()) throw failed("finish");
  file.commit();
  return shown.size();
}

}  // namespace fracviz::render
