#pragma once
// Comparing pictures (docs/figures.md, "How it is drawn": the regression tests): the luminance
// of a PNG, a 64-bit difference hash (dHash) of it, and a pixel tolerance on a common thumbnail.
// The figure baselines in tests/baselines/ (README.md there) are checked with these.
#include <cstdint>
#include <filesystem>
#include <vector>

class vtkImageData;

namespace fracviz::render {

// The default tolerances of a picture check (tests/baselines/README.md has the measurements): a
// picture passes when hashDistance <= kFigureMaxHash and pixelDifference <= kFigureMaxDiff. The
// figures under regression each have their own, measured (tests/baselines/tolerances.txt); these
// serve the checks of the machinery itself. The same picture drawn twice gives 0 and 0.
inline constexpr int kFigureMaxHash = 2;
inline constexpr double kFigureMaxDiff = 2e-4;

// Luminance (Rec. 601 luma, 0..255) row-major, top row first (as a PNG stores its rows; VTK keeps
// images bottom row first, so values[0] is the top-left pixel, not VTK's origin).
struct Luminance {
  int width = 0, height = 0;
  std::vector<double> values;  // width * height
  double at(int x, int y) const { return values[static_cast<std::size_t>(y) * width + x]; }
};

// Reads a PNG (grey, grey + alpha, RGB or RGBA; 8 or 16 bit) with vtkPNGReader. Alpha is ignored.
// Throws std::runtime_error naming the file if it is missing or not a readable PNG.
Luminance readLuminance(const std::filesystem::path& png);
// The same for an image in memory (e.g. OffscreenContext::capture(): RGB, bottom row first).
Luminance luminanceOf(vtkImageData& image);

// Area-average downscale (box filter) to width x height cells: each cell is the mean of the source
// pixels it covers, a pixel partly covered weighted by the covered fraction. Upscaling is allowed
// (each cell then takes the pixel it lies in). Throws std::invalid_argument on an empty image.
Luminance areaAverage(const Luminance& image, int width, int height);

// dHash: the image area-averaged to 9 x 8, then per row the 8 comparisons of neighbours; bit set
// where the left cell is darker than its right neighbour. Row 0 (top) is the most significant
// byte, column 0 its most significant bit. A uniform image hashes to 0, luminance increasing to the
// right to 0xFFFFFFFFFFFFFFFF.
std::uint64_t differenceHash(const Luminance& image);
// Number of differing bits, 0..64.
int hashDistance(std::uint64_t a, std::uint64_t b);

// Mean absolute luminance difference of the two images area-averaged to a common 128 x 128
// thumbnail, divided by 255: 0 identical, 1 black against white. Throws std::invalid_argument if
// the aspect ratios (width / height) differ by more than 1 %.
double pixelDifference(const Luminance& a, const Luminance& b);

// Standard deviation of the luminance over all pixels (0..255 scale).
double luminanceSpread(const Luminance& image);
// True for a picture with nothing on it: spread below 1.0 grey level, or fewer than 2 distinct
// values on the 128 x 128 thumbnail. A render that failed (cleared to one colour, or all black)
// has spread ~0; a real figure, even thin black axes on white, has several grey levels of spread
// (black lines covering 0.1 % of the pixels alone give 255 * sqrt(0.001 * 0.999) = 8).
bool looksBlank(const Luminance& image);

}  // namespace fracviz::render
