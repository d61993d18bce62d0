#include "render/FrameSequence.hpp"

#include "render/FrameScene.hpp"

namespace fracviz::render {

std::size_t renderFrameSequence(const std::filesystem::path& variantDirectory, const FrameSequenceOptions& options) {
  FrameScene scene(variantDirectory, options.width, options.height);
  const auto& frames = scene.frames();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    scene.show(k);
    scene.context().writePng(frames[k].file.parent_path() / ("frame_" + frames[k].number + ".png"));
    if (options.progress) options.progress(k + 1, frames.size());
  }
  return frames.size();
}

}  // namespace fracviz::render
