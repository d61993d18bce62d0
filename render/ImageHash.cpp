#include "render/ImageHash.hpp"

#include <vtkImageData.h>
#include <vtkOutputWindow.h>
#include <vtkPNGReader.h>
#include <vtkSmartPointer.h>
#include <vtkType.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <stdexcept>
#include <string>

namespace fracviz::render {

namespace {

constexpr int kThumbnail = 128;  // the common size pixelDifference and looksBlank compare on

// Rec. 601 luma from integer channels: 255 (299 R + 587 G + 114 B) / (1000 max) is one correctly
// rounded division of exact integers, so white is exactly 255 and equal colours give equal values.
template <class T>
Luminance lumaOf(const T* data, int width, int height, int components, double channelMax) {
  Luminance out;
  out.width = width;
  out.height = height;
  out.values.resize(static_cast<std::size_t>(width) * height);
  const double divisor = 1000.0 * channelMax;
  for (int y = 0; y < height; ++y) {
    // VTK's row 0 is the bottom row of the picture; ours is the top.
    const T* row = data + static_cast<std::size_t>(height - 1 - y) * width * components;
    for (int x = 0; x < width; ++x) {
      const T* p = row + static_cast<std::size_t>(x) * components;
      double weighted;
      if (components >= 3)
        weighted = 299.0 * p[0] + 587.0 * p[1] + 114.0 * p[2];
      else
        weighted = 1000.0 * p[0];  // grey (+ alpha)
      out.values[static_cast<std::size_t>(y) * width + x] = 255.0 * weighted / divisor;
    }
  }
  return out;
}

// The source pixels one output cell covers, with the fraction of the cell each one fills.
struct Tap {
  int source;
  double weight;
};

// Box filter along one axis from `from` pixels to `to` cells. In units of 1/to of a source pixel,
// cell i spans [i*from, (i+1)*from) and pixel s spans [s*to, (s+1)*to): the overlaps are exact
// integers, and each cell's weights (overlap / from) add up to 1.
std::vector<std::vector<Tap>> boxTaps(int from, int to) {
  std::vector<std::vector<Tap>> taps(static_cast<std::size_t>(to));
  const long long f = from, t = to;
  for (long long i = 0; i < t; ++i) {
    const long long begin = i * f, end = (i + 1) * f;
    for (long long s = begin / t; s < from && s * t < end; ++s) {
      const long long overlap = std::min(end, (s + 1) * t) - std::max(begin, s * t);
      if (overlap > 0)
        taps[static_cast<std::size_t>(i)].push_back(
            {static_cast<int>(s), static_cast<double>(overlap) / static_cast<double>(f)});
    }
  }
  return taps;
}

// CRC-32 of PNG chunks (ISO 3309, polynomial 0xEDB88320, as the PNG specification gives it).
std::uint32_t crc32(const unsigned char* data, std::size_t size) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = table[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// Checks a PNG's chunk structure before vtkPNGReader sees it: the signature, IHDR first, every
// chunk inside the file with a correct CRC, IDAT present, IEND last. VTK 9.1's reader crashes in its
// libpng error path on a truncated file (png_destroy_read_struct after the longjmp), so a file
// cut short or damaged must not reach it. Returns the reason, empty if the structure is sound.
std::string pngStructureProblem(const std::filesystem::path& png) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(png, ec);
  std::ifstream in(png, std::ios::binary);
  if (ec || !in) return "cannot open it";
  std::vector<unsigned char> bytes(static_cast<std::size_t>(size));
  // (istreambuf_iterator would do, but trips GCC 12's -Wnull-dereference inside <streambuf>.)
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size())))
    return "cannot read it";
  static constexpr unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (bytes.size() < 8 || !std::equal(kSignature, kSignature + 8, bytes.begin())) return "not a PNG file";
  auto be32 = [&](std::size_t at) {
    return std::uint32_t{bytes[at]} << 24 | std::uint32_t{bytes[at + 1]} << 16 |
           std::uint32_t{bytes[at + 2]} << 8 | std::uint32_t{bytes[at + 3]};
  };
  std::size_t at = 8;
  bool first = true, idat = false;
  while (true) {
    if (bytes.size() - at < 12) return "truncated (no IEND chunk)";
    const std::size_t length = be32(at);
    const std::string type(bytes.begin() + static_cast<std::ptrdiff_t>(at + 4),
                           bytes.begin() + static_cast<std::ptrdiff_t>(at + 8));
    if (length > bytes.size() - at - 12) return "truncated in its " + type + " chunk";
    if (crc32(bytes.data() + at + 4, length + 4) != be32(at + 8 + length))
      return "damaged (CRC error in its " + type + " chunk)";
    if (first && type != "IHDR") return "damaged (no IHDR chunk first)";
    first = false;
    idat = idat || type == "IDAT";
    at += 12 + length;
    if (type == "IEND") break;
  }
  if (!idat) return "damaged (no IDAT chunk)";
  return {};
}

void checkShape(const Luminance& image, const char* what) {
  if (image.width <= 0 || image.height <= 0 ||
      image.values.size() != static_cast<std::size_t>(image.width) * image.height)
    throw std::invalid_argument(std::string(what) + ": empty or inconsistent image (" +
                                std::to_string(image.width) + "x" + std::to_string(image.height) + ", " +
                                std::to_string(image.values.size()) + " values)");
}

}  // namespace

Luminance luminanceOf(vtkImageData& image) {
  int dims[3];
  image.GetDimensions(dims);
  const int components = image.GetNumberOfScalarComponents();
  if (dims[0] <= 0 || dims[1] <= 0 || dims[2] != 1 || components < 1 || components > 4 ||
      !image.GetScalarPointer())
    throw std::runtime_error("not a 2D grey, RGB or RGBA image");
  switch (image.GetScalarType()) {
    case VTK_UNSIGNED_CHAR:
      return lumaOf(static_cast<const unsigned char*>(image.GetScalarPointer()), dims[0], dims[1],
                    components, 255.0);
    case VTK_UNSIGNED_SHORT:
      return lumaOf(static_cast<const unsigned short*>(image.GetScalarPointer()), dims[0], dims[1],
                    components, 65535.0);
    default:
      throw std::runtime_error(std::string("pixels of type ") + image.GetScalarTypeAsString() +
                               ", expected 8 or 16 bit unsigned");
  }
}

Luminance readLuminance(const std::filesystem::path& png) {
  const std::string name = png.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(png, ec))
    throw std::runtime_error("cannot read image " + name + ": no such file");
  if (const std::string problem = pngStructureProblem(png); !problem.empty())
    throw std::runtime_error("cannot read image " + name + ": " + problem);
  auto reader = vtkSmartPointer<vtkPNGReader>::New();
  // VTK reports a broken file through its output window; the exception below says it instead.
  auto* output = vtkOutputWindow::GetInstance();
  const int mode = output->GetDisplayMode();
  output->SetDisplayModeToNever();
  reader->SetFileName(name.c_str());
  reader->Update();
  output->SetDisplayMode(mode);
  vtkImageData* image = reader->GetOutput();
  if (reader->GetErrorCode() != 0 || !image || image->GetNumberOfPoints() == 0)
    throw std::runtime_error("cannot read image " + name + ": broken PNG");
  try {
    return luminanceOf(*image);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("cannot read image " + name + ": " + e.what());
  }
}

// Written here rather than taken from VTK: vtkImageResize and vtkImageReslice interpolate (or
// apply a windowed-sinc kernel), so a downscale by a non-integer factor samples pixels near the
// cell centres and a thin line can vanish or appear depending on where it falls. The hash and the
// pixel tolerance want every pixel to count by the area it covers: the exact box average.
Luminance areaAverage(const Luminance& image, int width, int height) {
  checkShape(image, "areaAverage");
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("areaAverage: target size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is empty");
  const auto across = boxTaps(image.width, width);
  const auto down = boxTaps(image.height, height);
  // Rows first: every source row reduced to `width` cells, then the columns to `height`.
  std::vector<double> rows(static_cast<std::size_t>(image.height) * width, 0.0);
  for (int y = 0; y < image.height; ++y)
    for (int i = 0; i < width; ++i) {
      double sum = 0.0;
      for (const Tap& tap : across[static_cast<std::size_t>(i)]) sum += tap.weight * image.at(tap.source, y);
      rows[static_cast<std::size_t>(y) * width + i] = sum;
    }
  Luminance out;
  out.width = width;
  out.height = height;
  out.values.assign(static_cast<std::size_t>(width) * height, 0.0);
  for (int j = 0; j < height; ++j)
    for (const Tap& tap : down[static_cast<std::size_t>(j)])
      for (int i = 0; i < width; ++i)
        out.values[static_cast<std::size_t>(j) * width + i] +=
            tap.weight * rows[static_cast<std::size_t>(tap.source) * width + i];
  return out;
}

std::uint64_t differenceHash(const Luminance& image) {
  const Luminance cells = areaAverage(image, 9, 8);
  // Rounding in the weighted sums can leave two cells of a uniform area ~1e-13 apart; a step
  // below 1e-9 grey levels is not a difference in the picture, so it does not set a bit.
  constexpr double kTie = 1e-9;
  std::uint64_t hash = 0;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      hash <<= 1;
      if (cells.at(x, y) < cells.at(x + 1, y) - kTie) hash |= 1u;
    }
  return hash;
}

int hashDistance(std::uint64_t a, std::uint64_t b) { return std::popcount(a ^ b); }

double pixelDifference(const Luminance& a, const Luminance& b) {
  checkShape(a, "pixelDifference");
  checkShape(b, "pixelDifference");
  const double aspectA = static_cast<double>(a.width) / a.height;
  const double aspectB = static_cast<double>(b.width) / b.height;
  if (std::abs(aspectA - aspectB) > 0.01 * std::max(aspectA, aspectB))
    throw std::invalid_argument("pixelDifference: aspect ratios differ (" + std::to_string(a.width) + "x" +
                                std::to_string(a.height) + " against " + std::to_string(b.width) + "x" +
                                std::to_string(b.height) + ")");
  const Luminance ta = areaAverage(a, kThumbnail, kThumbnail);
  const Luminance tb = areaAverage(b, kThumbnail, kThumbnail);
  double sum = 0.0;
  for (std::size_t k = 0; k < ta.values.size(); ++k) sum += std::abs(ta.values[k] - tb.values[k]);
  return sum / static_cast<double>(ta.values.size()) / 255.0;
}

double luminanceSpread(const Luminance& image) {
  checkShape(image, "luminanceSpread");
  const auto n = static_cast<double>(image.values.size());
  double mean = 0.0;
  for (double v : image.values) mean += v;
  mean /= n;
  double squares = 0.0;
  for (double v : image.values) squares += (v - mean) * (v - mean);
  return std::sqrt(squares / n);
}

bool looksBlank(const Luminance& image) {
  if (luminanceSpread(image) < 1.0) return true;
  // Distinct values on the thumbnail, values closer than 1e-6 grey levels counted as one.
  Luminance thumb = areaAverage(image, kThumbnail, kThumbnail);
  std::sort(thumb.values.begin(), thumb.values.end());
  return thumb.values.back() - thumb.values.front() < 1e-6;
}

}  // namespace fracviz::render
