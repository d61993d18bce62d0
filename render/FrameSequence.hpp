#pragma once
// A run's VTK frames as pictures (docs/output-format.md, "frames/"): every
// frames/particles_NNNNNN.vtp (or .vtu) of a variant drawn to frames/frame_NNNNNN.png, as
// FrameScene draws them.
#include <cstddef>
#include <filesystem>
#include <functional>

namespace fracviz::render {

struct FrameSequenceOptions {
  int width = 1280, height = 720;  // pixels
  // Called after every picture written, with the number written so far and the number of frames.
  std::function<void(std::size_t done, std::size_t total)> progress;
};

// Renders every frames/particles_NNNNNN.vtp of a variant directory to frames/frame_NNNNNN.png
// (same NNNNNN), each PNG under a temporary name, then renamed. Returns the number of PNGs written.
// Throws std::runtime_error as FrameScene's constructor does.
std::size_t renderFrameSequence(const std::filesystem::path& variantDirectory, const FrameSequenceOptions& options);

}  // namespace fracviz::render
