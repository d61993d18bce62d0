// Drawing off-screen and comparing pictures (render/: OffscreenContext, ImageHash). Every test
// draws through OSMesa into memory: no X server, no DISPLAY (ctest runs them with DISPLAY unset
// too). The numbers asserted on the renders were measured with Mesa's llvmpipe (Debian 12).
#include "render/ImageHash.hpp"
#include "render/OffscreenContext.hpp"
#include "TempDir.hpp"

#include <catch2/catch.hpp>
#include <vtkActor.h>
#include <vtkAxis.h>
#include <vtkCamera.h>
#include <vtkChartXY.h>
#include <vtkContextScene.h>
#include <vtkContextView.h>
#include <vtkDoubleArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkPlot.h>
#include <vtkPNGWriter.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTable.h>
#include <vtkUnsignedCharArray.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace fracviz::render;

namespace {

constexpr int kSize = 200;
// The background of the sphere scenes, and the bytes it must come back as: 0.2, 0.3, 0.4 of 255.
constexpr double kBackground[3] = {0.2, 0.3, 0.4};
constexpr std::array<int, 3> kBackgroundBytes = {51, 76, 102};  // 76.5 may round either way: +-1

using Rgb = std::array<int, 3>;

Rgb pixel(vtkImageData& image, int x, int y) {  // VTK's (x, y): y = 0 is the bottom row
  const auto* p = static_cast<const unsigned char*>(image.GetScalarPointer(x, y, 0));
  return {p[0], p[1], p[2]};
}

std::vector<unsigned char> bytes(vtkImageData& image) {
  const auto* p = static_cast<const unsigned char*>(image.GetScalarPointer());
  const auto n = static_cast<std::size_t>(image.GetNumberOfPoints()) * image.GetNumberOfScalarComponents();
  return {p, p + n};
}

// How many entries differ (-1: other lengths). Compared this way rather than as vectors so that
// Catch does not print 10^5 elements when it expands the expression.
template <class T>
long differing(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return -1;
  long n = 0;
  for (std::size_t k = 0; k < a.size(); ++k) n += a[k] != b[k] ? 1 : 0;
  return n;
}

// A white sphere at (x, y, 0) seen from +z by a fixed camera (it does not follow the sphere), on
// the kBackground colour, added to `ctx`. Visible half-width at z = 0: 10 tan(15 deg) = 2.68.
void addSphereScene(OffscreenContext& ctx, double x, double y, double radius) {
  auto sphere = vtkSmartPointer<vtkSphereSource>::New();
  sphere->SetCenter(x, y, 0.0);
  sphere->SetRadius(radius);
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(48);
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(sphere->GetOutputPort());
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  renderer->AddActor(actor);
  renderer->SetBackground(kBackground[0], kBackground[1], kBackground[2]);
  vtkCamera* camera = renderer->GetActiveCamera();
  camera->SetPosition(0.0, 0.0, 10.0);
  camera->SetFocalPoint(0.0, 0.0, 0.0);
  camera->SetViewUp(0.0, 1.0, 0.0);
  camera->SetViewAngle(30.0);
  renderer->ResetCameraClippingRange();
  ctx.window()->AddRenderer(renderer);
}

// The sphere scene drawn in a context of its own.
vtkSmartPointer<vtkImageData> renderSphere(double x, double y = 0.0, double radius = 1.0) {
  OffscreenContext ctx(kSize, kSize);
  addSphereScene(ctx, x, y, radius);
  return ctx.capture();
}

// A sine line on a vtkChartXY, white background (VTK's default for a context view).
vtkSmartPointer<vtkImageData> renderChart(int width, int height) {
  OffscreenContext ctx(width, height);
  auto view = vtkSmartPointer<vtkContextView>::New();
  view->SetRenderWindow(ctx.window());
  view->GetRenderer()->SetBackground(1.0, 1.0, 1.0);
  auto chart = vtkSmartPointer<vtkChartXY>::New();
  view->GetScene()->AddItem(chart);
  auto table = vtkSmartPointer<vtkTable>::New();
  auto x = vtkSmartPointer<vtkDoubleArray>::New();
  x->SetName("t");
  auto y = vtkSmartPointer<vtkDoubleArray>::New();
  y->SetName("sin t");
  table->AddColumn(x);
  table->AddColumn(y);
  table->SetNumberOfRows(100);
  for (int i = 0; i < 100; ++i) {
    table->SetValue(i, 0, 0.1 * i);
    table->SetValue(i, 1, std::sin(0.1 * i));
  }
  vtkPlot* line = chart->AddPlot(vtkChart::LINE);
  line->SetInputData(table, 0, 1);
  line->SetColor(255, 0, 0, 255);
  line->SetWidth(2.0);
  chart->GetAxis(vtkAxis::BOTTOM)->SetTitle("time (s)");
  chart->GetAxis(vtkAxis::LEFT)->SetTitle("value");
  return ctx.capture();
}

Luminance filled(int width, int height, double value) {
  return {width, height, std::vector<double>(static_cast<std::size_t>(width) * height, value)};
}

Luminance gradient(int width, int height, bool increasingToTheRight) {
  Luminance image = filled(width, height, 0.0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double v = 255.0 * x / (width - 1);
      image.values[static_cast<std::size_t>(y) * width + x] = increasingToTheRight ? v : 255.0 - v;
    }
  return image;
}

}  // namespace

TEST_CASE("OffscreenContext draws a sphere on the background colour", "[render]") {
  auto image = renderSphere(0.0);
  int dims[3];
  image->GetDimensions(dims);
  REQUIRE(dims[0] == kSize);
  REQUIRE(dims[1] == kSize);
  REQUIRE(image->GetNumberOfScalarComponents() == 3);

  const Luminance luma = luminanceOf(*image);
  CHECK_FALSE(looksBlank(luma));
  CHECK(luminanceSpread(luma) > 20.0);

  // The headlight faces the sphere's centre: a white surface lit head-on.
  const Rgb centre = pixel(*image, kSize / 2, kSize / 2);
  for (int c = 0; c < 3; ++c) CHECK(centre[static_cast<std::size_t>(c)] >= 200);

  for (auto [x, y] : {std::array<int, 2>{0, 0}, {kSize - 1, 0}, {0, kSize - 1}, {kSize - 1, kSize - 1}}) {
    const Rgb corner = pixel(*image, x, y);
    INFO("corner (" << x << ", " << y << "): " << corner[0] << " " << corner[1] << " " << corner[2]);
    for (std::size_t c = 0; c < 3; ++c) CHECK(std::abs(corner[c] - kBackgroundBytes[c]) <= 1);
  }
}

TEST_CASE("the same scene rendered in two contexts is byte-identical", "[render]") {
  auto first = renderSphere(0.3, -0.2);
  auto second = renderSphere(0.3, -0.2);
  REQUIRE(differing(bytes(*first), bytes(*second)) == 0);
  const Luminance a = luminanceOf(*first), b = luminanceOf(*second);
  CHECK(hashDistance(differenceHash(a), differenceHash(b)) == 0);
  CHECK(pixelDifference(a, b) == 0.0);

  auto chartA = renderChart(400, 300);
  auto chartB = renderChart(400, 300);
  CHECK(differing(bytes(*chartA), bytes(*chartB)) == 0);
}

TEST_CASE("a vtkChartXY line plot draws axes and its line on white", "[render]") {
  auto image = renderChart(400, 300);
  const Luminance luma = luminanceOf(*image);
  CHECK_FALSE(looksBlank(luma));
  int dark = 0, white = 0, red = 0;
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 400; ++x) {
      const Rgb p = pixel(*image, x, y);
      if (luma.at(x, 299 - y) < 100.0 && p[0] < 100) ++dark;  // axes, ticks, labels: black-ish
      if (p[0] == 255 && p[1] == 255 && p[2] == 255) ++white;
      if (p[0] > 200 && p[1] < 80 && p[2] < 80) ++red;  // the plotted line
    }
  INFO("dark " << dark << ", white " << white << ", red " << red << " of " << 400 * 300);
  CHECK(dark > 500);            // two axes of ~300 px, ticks and the label glyphs
  CHECK(white > 400 * 300 / 2); // mostly the white background
  CHECK(red > 300);             // a 2-pixel line across the plot area
  const Rgb corner = pixel(*image, 0, 0);
  CHECK(corner == Rgb{255, 255, 255});
}

TEST_CASE("a capture written as PNG reads back top row first", "[render]") {
  TempDir dir;
  const auto png = dir.path() / "sphere_high.png";
  {
    // The sphere in the upper half of the picture.
    OffscreenContext ctx(kSize, kSize);
    addSphereScene(ctx, 0.0, 1.3, 1.0);
    const Luminance inMemory = luminanceOf(*ctx.capture());
    ctx.writePng(png);
    const Luminance fromFile = readLuminance(png);
    REQUIRE(fromFile.width == kSize);
    REQUIRE(fromFile.height == kSize);
    CHECK(differing(fromFile.values, inMemory.values) == 0);
  }
  const Luminance luma = readLuminance(png);
  const double background = (299.0 * 51 + 587.0 * 76 + 114.0 * 102) / 1000.0;  // 71.49
  CHECK(luma.at(kSize / 2, kSize / 4) > 150.0);                      // upper quarter: the sphere
  CHECK(std::abs(luma.at(kSize / 2, 3 * kSize / 4) - background) < 1.0);  // lower quarter: background
}

TEST_CASE("looksBlank differenceHash and areaAverage on images with known answers", "[render]") {
  SECTION("a single colour is blank and hashes to 0") {
    for (double grey : {0.0, 71.489, 255.0}) {
      const Luminance flat = filled(173, 91, grey);  // sizes that do not divide into 9 x 8
      CHECK(looksBlank(flat));
      CHECK(luminanceSpread(flat) == Approx(0.0).margin(1e-9));
      CHECK(differenceHash(flat) == 0u);
    }
  }
  SECTION("a real render is not blank") {
    CHECK_FALSE(looksBlank(luminanceOf(*renderSphere(0.0))));
    CHECK_FALSE(looksBlank(luminanceOf(*renderChart(400, 300))));
  }
  SECTION("gradients: brighter to the right sets every bit, darker to the right none") {
    CHECK(differenceHash(gradient(173, 91, true)) == 0xFFFFFFFFFFFFFFFFu);
    CHECK(differenceHash(gradient(173, 91, false)) == 0u);
    CHECK(hashDistance(differenceHash(gradient(50, 50, true)), differenceHash(gradient(50, 50, false))) == 64);
    CHECK_FALSE(looksBlank(gradient(173, 91, true)));
    // Spread of a uniform ramp 0..255 over n points: 255 sqrt((n+1) / (12 (n-1))).
    CHECK(luminanceSpread(gradient(173, 91, true)) == Approx(255.0 * std::sqrt(174.0 / (12.0 * 172.0))));
  }
  SECTION("rows alternating brighter and darker to the right: bytes alternate 0xFF, 0x00") {
    Luminance rows = filled(9, 8, 0.0);  // already 9 x 8: the downscale keeps every value
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 9; ++x)
        rows.values[static_cast<std::size_t>(y) * 9 + x] = y % 2 == 0 ? 10.0 * x : 80.0 - 10.0 * x;
    CHECK(differenceHash(rows) == 0xFF00FF00FF00FF00u);
    // Top row is the most significant byte: darker to the right on top only.
    Luminance top = filled(9, 8, 0.0);
    for (int x = 0; x < 9; ++x) top.values[static_cast<std::size_t>(x)] = 8.0 - x;
    for (int y = 1; y < 8; ++y)
      for (int x = 0; x < 9; ++x) top.values[static_cast<std::size_t>(y) * 9 + x] = x;
    CHECK(differenceHash(top) == 0x00FFFFFFFFFFFFFFu);
  }
  SECTION("the downscale is the exact area average") {
    // 3 pixels into 2 cells: each cell covers 1.5 pixels.
    const Luminance row{3, 1, {0.0, 90.0, 180.0}};
    const Luminance cells = areaAverage(row, 2, 1);
    CHECK(cells.values[0] == Approx((0.0 + 0.5 * 90.0) / 1.5));    // 30
    CHECK(cells.values[1] == Approx((0.5 * 90.0 + 180.0) / 1.5));  // 150
    // A one-pixel line in a 10-pixel-wide cell counts by its area, wherever it falls.
    for (int column = 0; column < 20; ++column) {
      Luminance line = filled(20, 4, 0.0);
      for (int y = 0; y < 4; ++y) line.values[static_cast<std::size_t>(y) * 20 + column] = 255.0;
      const Luminance two = areaAverage(line, 2, 1);
      CHECK(two.values[static_cast<std::size_t>(column / 10)] == Approx(25.5));
      CHECK(two.values[static_cast<std::size_t>(1 - column / 10)] == Approx(0.0).margin(1e-12));
    }
    // The mean is kept by any downscale.
    const Luminance ramp = gradient(173, 91, true);
    const Luminance small = areaAverage(ramp, 9, 8);
    double mean = 0.0;
    for (double v : small.values) mean += v;
    CHECK(mean / 72.0 == Approx(127.5));
  }
  SECTION("popcount distance") {
    CHECK(hashDistance(0u, 0u) == 0);
    CHECK(hashDistance(0u, 0xFFFFFFFFFFFFFFFFu) == 64);
    CHECK(hashDistance(0x0Fu, 0xF0u) == 8);
  }
  SECTION("pixelDifference: 0 identical, 1 black against white, rejects another aspect ratio") {
    const Luminance white = filled(300, 200, 255.0), black = filled(300, 200, 0.0);
    CHECK(pixelDifference(white, white) == 0.0);
    CHECK(pixelDifference(white, black) == Approx(1.0));
    CHECK(pixelDifference(white, filled(150, 100, 127.5)) == Approx(0.5));  // same aspect, other size
    CHECK_THROWS_WITH(pixelDifference(white, filled(200, 200, 0.0)), Catch::Contains("aspect"));
    CHECK_NOTHROW(pixelDifference(filled(1000, 1000, 0.0), filled(1005, 1000, 0.0)));  // 0.5 %
  }
}

TEST_CASE("a sphere moved from left to right changes the hash and the pixels", "[render]") {
  const Luminance left = luminanceOf(*renderSphere(-1.4));
  const Luminance right = luminanceOf(*renderSphere(1.4));
  const int distance = hashDistance(differenceHash(left), differenceHash(right));
  const double difference = pixelDifference(left, right);
  INFO("hash distance " << distance << ", pixel difference " << difference);
  // Measured: 16 bits (a mirror image flips the dHash bits of every row the sphere covers), 0.097.
  CHECK(distance > kFigureMaxHash);
  CHECK(distance >= 12);
  CHECK(difference > 0.01);
  CHECK(difference > kFigureMaxDiff);
  // A small move, 0.05 of the radius (1.9 pixels here), is caught by the pixel tolerance.
  const Luminance nudged = luminanceOf(*renderSphere(-1.35));
  const double nudgedDifference = pixelDifference(left, nudged);
  INFO("nudged: hash distance " << hashDistance(differenceHash(left), differenceHash(nudged))
                                 << ", pixel difference " << nudgedDifference);
  CHECK(nudgedDifference > kFigureMaxDiff);
}

TEST_CASE("readLuminance reads grey and RGB with or without alpha in 8 and 16 bit", "[render]") {
  TempDir dir;
  // A 2 x 1 picture per pixel type: left pixel `first`, right pixel `second` (channel values).
  auto write = [&](const char* name, int type, int components, std::array<double, 4> first,
                   std::array<double, 4> second) {
    auto image = vtkSmartPointer<vtkImageData>::New();
    image->SetDimensions(2, 1, 1);
    image->AllocateScalars(type, components);
    for (int c = 0; c < components; ++c) {
      image->SetScalarComponentFromDouble(0, 0, 0, c, first[static_cast<std::size_t>(c)]);
      image->SetScalarComponentFromDouble(1, 0, 0, c, second[static_cast<std::size_t>(c)]);
    }
    const auto file = dir.path() / name;
    auto writer = vtkSmartPointer<vtkPNGWriter>::New();
    writer->SetFileName(file.string().c_str());
    writer->SetInputData(image);
    writer->Write();
    return readLuminance(file);
  };
  const Luminance grey = write("grey.png", VTK_UNSIGNED_CHAR, 1, {10, 0, 0, 0}, {250, 0, 0, 0});
  REQUIRE(grey.width == 2);
  REQUIRE(grey.height == 1);
  CHECK(grey.values == std::vector<double>{10.0, 250.0});
  const Luminance greyAlpha = write("grey_alpha.png", VTK_UNSIGNED_CHAR, 2, {10, 0, 0, 0}, {250, 7, 0, 0});
  CHECK(greyAlpha.values == std::vector<double>{10.0, 250.0});  // alpha ignored
  const Luminance rgb = write("rgb.png", VTK_UNSIGNED_CHAR, 3, {255, 0, 0, 0}, {255, 255, 255, 0});
  CHECK(rgb.values[0] == Approx(0.299 * 255));
  CHECK(rgb.values[1] == 255.0);  // exactly: (299 + 587 + 114) * 255 / 1000
  const Luminance rgba = write("rgba.png", VTK_UNSIGNED_CHAR, 4, {0, 255, 0, 128}, {0, 0, 255, 0});
  CHECK(rgba.values[0] == Approx(0.587 * 255));
  CHECK(rgba.values[1] == Approx(0.114 * 255));
  const Luminance deep = write("grey16.png", VTK_UNSIGNED_SHORT, 1, {65535, 0, 0, 0}, {32768, 0, 0, 0});
  CHECK(deep.values[0] == 255.0);
  CHECK(deep.values[1] == Approx(32768.0 * 255.0 / 65535.0));
  const Luminance deepRgb = write("rgb16.png", VTK_UNSIGNED_SHORT, 3, {0, 0, 65535, 0}, {65535, 65535, 65535, 0});
  CHECK(deepRgb.values[0] == Approx(0.114 * 255));
  CHECK(deepRgb.values[1] == 255.0);
}

TEST_CASE("readLuminance names the file it cannot read", "[render]") {
  TempDir dir;
  const auto missing = dir.path() / "missing.png";
  CHECK_THROWS_WITH(readLuminance(missing), Catch::Contains(missing.string()));
  const auto text = dir.path() / "not_a_picture.png";
  std::ofstream(text) << "this is not a PNG\n";
  CHECK_THROWS_WITH(readLuminance(text), Catch::Contains(text.string()) && Catch::Contains("not a PNG"));

  // A picture cut short or with a damaged byte: refused before VTK's reader (which crashes on a
  // truncated file) sees it.
  const auto good = dir.path() / "good.png";
  {
    OffscreenContext ctx(64, 48);
    auto renderer = vtkSmartPointer<vtkRenderer>::New();
    renderer->SetBackground(kBackground[0], kBackground[1], kBackground[2]);
    ctx.window()->AddRenderer(renderer);
    ctx.writePng(good);
  }
  REQUIRE(readLuminance(good).width == 64);
  std::string bytes(static_cast<std::size_t>(std::filesystem::file_size(good)), '\0');
  std::ifstream(good, std::ios::binary).read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  REQUIRE(bytes.size() > 60);
  const auto cut = dir.path() / "cut.png";
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() - 20);
  CHECK_THROWS_WITH(readLuminance(cut), Catch::Contains(cut.string()) && Catch::Contains("truncated"));
  const auto damaged = dir.path() / "damaged.png";
  std::string flipped = bytes;
  flipped[40] = static_cast<char>(flipped[40] ^ 0x10);
  std::ofstream(damaged, std::ios::binary) << flipped;
  CHECK_THROWS_WITH(readLuminance(damaged), Catch::Contains(damaged.string()) && Catch::Contains("CRC"));
}

TEST_CASE("OffscreenContext rejects a bad size and names it", "[render]") {
  CHECK_THROWS_WITH(OffscreenContext(0, 0), Catch::Contains("0x0"));
  CHECK_THROWS_WITH(OffscreenContext(-5, 100), Catch::Contains("-5x100"));
  CHECK_THROWS_WITH(OffscreenContext(100000, 10), Catch::Contains("100000x10"));
}
