#pragma once
// A run's VTK frames as one fixed scene to draw them in (docs/output-format.md, "frames/"): every
// frames/particles_NNNNNN.vtp (or .vtu) of a variant, the spheres at their true radius coloured by
// speed, the walls, the time; colour scale and camera fixed over the whole sequence so that the
// pictures can be played as a film. The PNG sequence (FrameSequence) and the movie (FrameMovie)
// draw through it. VTK stays in the implementation.
#include "render/OffscreenContext.hpp"

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace fracviz::render {

class FrameScene {
 public:
  struct Frame {
    std::string number;          // as in the file name, six digits or more
    std::filesystem::path file;  // particles_<number>.vtp or .vtu
    double time = 0;             // s, the frame's field data `time`
  };

  // Reads every frame once (for the colour range, the camera and the times) and sets the scene up
  // in an off-screen context of `width` x `height` pixels. Throws std::runtime_error naming the
  // directory when it holds no VTK frames (or both kinds), or naming the file when a frame cannot
  // be read or lacks the arrays `radius`, `velocity` or the field `time`.
  FrameScene(const std::filesystem::path& variantDirectory, int width, int height);
  ~FrameScene();
  FrameScene(const FrameScene&) = delete;
  FrameScene& operator=(const FrameScene&) = delete;

  // In frame order.
  const std::vector<Frame>& frames() const;

  // Puts frame `k` in the scene, with its time label; context().writePng() or capture() draws it.
  void show(std::size_t k);
  OffscreenContext& context();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fracviz::render
