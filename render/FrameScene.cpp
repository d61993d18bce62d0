#include "render/FrameScene.hpp"

#include "render/OffscreenContext.hpp"

#include <vtkActor.h>
#include <vtkArrayCalculator.h>
#include <vtkCell.h>
#include <vtkCellArray.h>
#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkDataSet.h>
#include <vtkFieldData.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGeometryFilter.h>
#include <vtkGlyph3D.h>
#include <vtkIdList.h>
#include <vtkLookupTable.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkXMLGenericDataObjectReader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

namespace fracviz::render {
namespace {

// The particles_NNNNNN.vtp (or .vtu) of DIR/frames in frame order.
std::vector<FrameScene::Frame> framesOf(const std::filesystem::path& variantDirectory) {
  const auto directory = variantDirectory / "frames";
  const std::string none = variantDirectory.string() +
                           ": the variant has no VTK frames (frames/particles_NNNNNN.vtp or .vtu); the scene "
                           "writes them unless it sets \"output\": {\"vtk\": false}";
  if (!std::filesystem::is_directory(directory)) throw std::runtime_error(none);
  static const std::regex name(R"(particles_([0-9]{6,})\.vt[pu])");
  std::vector<FrameScene::Frame> frames;
  for (const auto& entry : std::filesystem::directory_iterator(directory)) {
    std::smatch match;
    const std::string file = entry.path().filename().string();
    if (entry.is_regular_file() && std::regex_match(file, match, name)) frames.push_back({match[1].str(), entry.path(), 0.0});
  }
  if (frames.empty()) throw std::runtime_error(none);
  for (const auto& frame : frames)
    if (frame.file.extension() != frames.front().file.extension())
      throw std::runtime_error(directory.string() + ": holds both .vtp and .vtu frames (" +
                               frame.file.filename().string() + ", " + frames.front().file.filename().string() +
                               "); one run writes one kind");
  std::sort(frames.begin(), frames.end(), [](const FrameScene::Frame& a, const FrameScene::Frame& b) {
    return a.number.size() != b.number.size() ? a.number.size() < b.number.size() : a.number < b.number;
  });
  return frames;
}

// Reads one frame through the pipeline (reader -> speed) and checks that it is a particles frame.
// VTK's error messages stay quiet while it lives: a frame that cannot be parsed is reported by
// readFrame, naming its file, instead of through VTK's log on the terminal.
class QuietVtk {
 public:
  QuietVtk() : was_(vtkObject::GetGlobalWarningDisplay()) { vtkObject::GlobalWarningDisplayOff(); }
  ~QuietVtk() { vtkObject::SetGlobalWarningDisplay(was_); }
  QuietVtk(const QuietVtk&) = delete;
  QuietVtk& operator=(const QuietVtk&) = delete;

 private:
  int was_;
};

vtkDataSet* readFrame(vtkXMLGenericDataObjectReader* reader, vtkArrayCalculator* speed, const std::filesystem::path& file) {
  reader->SetFileName(file.string().c_str());
  {
    const QuietVtk quiet;
    speed->Update();
  }
  vtkDataSet* frame = vtkDataSet::SafeDownCast(speed->GetOutput());
  const char* missing = nullptr;
  if (!frame) missing = "data set";
  else if (!frame->GetPointData()->GetArray("radius")) missing = "point array 'radius'";
  else if (!frame->GetPointData()->GetArray("velocity")) missing = "point array 'velocity'";
  else if (!frame->GetFieldData()->GetArray("time")) missing = "field data 'time'";
  if (missing)
    throw std::runtime_error(file.string() + ": unreadable or not a particles frame (no " + missing + ")");
  return frame;
}

// What stays fixed over the sequence: the box of every sphere of every frame and of the walls,
// and the largest speed.
struct SequenceExtent {
  std::array<double, 6> bounds{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                               std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                               std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  double maxSpeed = 0.0;

  void include(const double p[3], double pad) {
    for (std::size_t a = 0; a < 3; ++a) {
      bounds[2 * a] = std::min(bounds[2 * a], p[a] - pad);
      bounds[2 * a + 1] = std::max(bounds[2 * a + 1], p[a] + pad);
    }
  }
  void includeSpheres(vtkDataSet* frame) {
    vtkDataArray* radius = frame->GetPointData()->GetArray("radius");
    vtkDataArray* speed = frame->GetPointData()->GetArray("speed");
    for (vtkIdType i = 0; i < frame->GetNumberOfPoints(); ++i) {
      include(frame->GetPoint(i), radius->GetTuple1(i));
      if (std::isfinite(speed->GetTuple1(i))) maxSpeed = std::max(maxSpeed, speed->GetTuple1(i));
    }
  }
};

// Viridis (perceptually uniform, legible in grey) sampled into a lookup table over [0, top].
vtkSmartPointer<vtkLookupTable> speedColours(double top) {
  auto ramp = vtkSmartPointer<vtkColorTransferFunction>::New();
  ramp->AddRGBPoint(0.00, 0.267, 0.005, 0.329);
  ramp->AddRGBPoint(0.25, 0.229, 0.322, 0.545);
  ramp->AddRGBPoint(0.50, 0.128, 0.567, 0.551);
  ramp->AddRGBPoint(0.75, 0.369, 0.789, 0.383);
  ramp->AddRGBPoint(1.00, 0.993, 0.906, 0.144);
  auto table = vtkSmartPointer<vtkLookupTable>::New();
  constexpr int entries = 256;
  table->SetNumberOfTableValues(entries);
  for (int i = 0; i < entries; ++i) {
    double rgb[3];
    ramp->GetColor(i / double(entries - 1), rgb);
    table->SetTableValue(i, rgb[0], rgb[1], rgb[2], 1.0);
  }
  table->SetTableRange(0.0, top);
  return table;
}

// Zooms the renderer's camera so that the box's picture fills `fill` of the viewport in its
// tighter direction (the box's corners in view coordinates, -1..1; twice, as a perspective zoom
// scales them only nearly in proportion).
void fitCamera(vtkRenderer* renderer, const std::array<double, 6>& box, double fill) {
  renderer->ResetCamera(box.data());
  for (int pass = 0; pass < 2; ++pass) {
    double extent = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
      renderer->SetWorldPoint(box[corner & 1], box[2 + ((corner >> 1) & 1)], box[4 + ((corner >> 2) & 1)], 1.0);
      renderer->WorldToView();
      const double* v = renderer->GetViewPoint();
      extent = std::max({extent, std::abs(v[0]), std::abs(v[1])});
    }
    if (extent > 0.0) renderer->GetActiveCamera()->Zoom(fill / extent);
  }
  renderer->ResetCameraClippingRange(box.data());
}

// The walls' polygons ordered from the farthest to the nearest seen from the camera.
vtkSmartPointer<vtkPolyData> backToFront(vtkPolyData* walls, vtkCamera* camera) {
  double eye[3], forward[3];
  camera->GetPosition(eye);
  camera->GetDirectionOfProjection(forward);
  std::vector<std::pair<double, vtkIdType>> depths;
  for (vtkIdType c = 0; c < walls->GetNumberOfCells(); ++c) {
    vtkCell* cell = walls->GetCell(c);
    double sum = 0.0;
    const int corners = static_cast<int>(cell->GetNumberOfPoints());
    for (int k = 0; k < corners; ++k) {
      double p[3];
      walls->GetPoint(cell->GetPointId(k), p);
      sum += (p[0] - eye[0]) * forward[0] + (p[1] - eye[1]) * forward[1] + (p[2] - eye[2]) * forward[2];
    }
    depths.emplace_back(sum / std::max(1, corners), c);
  }
  std::sort(depths.begin(), depths.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  auto polygons = vtkSmartPointer<vtkCellArray>::New();
  for (const auto& [depth, c] : depths) polygons->InsertNextCell(walls->GetCell(c)->GetPointIds());
  auto sorted = vtkSmartPointer<vtkPolyData>::New();
  sorted->SetPoints(walls->GetPoints());
  sorted->SetPolys(polygons);
  return sorted;
}

void styleText(vtkTextProperty* text, int size) {
  text->SetFontFamilyToArial();
  text->SetFontSize(size);
  text->SetColor(0.05, 0.05, 0.05);
  text->ShadowOff();
  text->ItalicOff();
}

}  // namespace

struct FrameScene::Impl {
  std::vector<Frame> frames;
  OffscreenContext context;  // one GL context for the whole sequence
  // The pipeline, built once; only the reader's file name changes from frame to frame.
  vtkSmartPointer<vtkXMLGenericDataObjectReader> reader = vtkSmartPointer<vtkXMLGenericDataObjectReader>::New();
  vtkSmartPointer<vtkArrayCalculator> speed = vtkSmartPointer<vtkArrayCalculator>::New();  // |velocity|, m/s
  vtkSmartPointer<vtkTextActor> clock = vtkSmartPointer<vtkTextActor>::New();  // the frame's time

  Impl(const std::filesystem::path& variantDirectory, int width, int height);
};

FrameScene::Impl::Impl(const std::filesystem::path& variantDirectory, int width, int height)
    : frames(framesOf(variantDirectory)), context(width, height) {
  speed->SetInputConnection(reader->GetOutputPort());
  speed->SetAttributeTypeToPointData();
  speed->AddVectorArrayName("velocity");
  speed->SetFunction("mag(velocity)");
  speed->SetResultArrayName("speed");

  // First pass: the fixed colour range and camera box, and each frame's time.
  SequenceExtent extent;
  for (auto& frame : frames) {
    vtkDataSet* data = readFrame(reader, speed, frame.file);
    extent.includeSpheres(data);
    frame.time = data->GetFieldData()->GetArray("time")->GetTuple1(0);
  }

  // The walls, if the run has any (walls.vtp absent, empty or unreadable: none drawn).
  vtkSmartPointer<vtkPolyData> walls;
  const auto wallsFile = variantDirectory / "frames" / ("walls" + frames.front().file.extension().string());
  if (std::filesystem::exists(wallsFile)) {
    auto wallsReader = vtkSmartPointer<vtkXMLGenericDataObjectReader>::New();
    wallsReader->SetFileName(wallsFile.string().c_str());
    auto surface = vtkSmartPointer<vtkGeometryFilter>::New();  // a .vtu's quads as polygons
    surface->SetInputConnection(wallsReader->GetOutputPort());
    {
      const QuietVtk quiet;
      surface->Update();
    }
    if (surface->GetOutput()->GetNumberOfCells() > 0) {
      walls = surface->GetOutput();
      for (vtkIdType i = 0; i < walls->GetNumberOfPoints(); ++i) extent.include(walls->GetPoint(i), 0.0);
    }
  }
  if (!(extent.bounds[0] <= extent.bounds[1])) extent.bounds = {-1, 1, -1, 1, -1, 1};  // no sphere, no wall
  const double topSpeed = extent.maxSpeed > 0.0 ? extent.maxSpeed : 1.0;

  // Spheres: a unit sphere scaled by each point's radius, coloured by its speed.
  auto ball = vtkSmartPointer<vtkSphereSource>::New();
  ball->SetRadius(1.0);
  ball->SetThetaResolution(32);
  ball->SetPhiResolution(20);
  auto glyph = vtkSmartPointer<vtkGlyph3D>::New();
  glyph->SetInputConnection(speed->GetOutputPort());
  glyph->SetSourceConnection(ball->GetOutputPort());
  glyph->OrientOff();
  glyph->SetScaleModeToScaleByScalar();
  glyph->SetScaleFactor(1.0);
  glyph->SetColorModeToColorByScalar();
  glyph->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "radius");  // scale
  glyph->SetInputArrayToProcess(3, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "speed");   // colour
  auto colours = speedColours(topSpeed);
  auto sphereMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  sphereMapper->SetInputConnection(glyph->GetOutputPort());
  sphereMapper->SetLookupTable(colours);
  sphereMapper->UseLookupTableScalarRangeOn();
  sphereMapper->SetScalarModeToUsePointData();
  sphereMapper->ScalarVisibilityOn();
  auto spheres = vtkSmartPointer<vtkActor>::New();
  spheres->SetMapper(sphereMapper);
  spheres->GetProperty()->SetSpecular(0.3);
  spheres->GetProperty()->SetSpecularPower(30);

  const double scale = height / 720.0;  // fonts follow the picture's height
  const int fontSize = std::max(10, static_cast<int>(std::lround(24 * scale)));

  // The scene on the left, the colour scale in a strip on the right.
  constexpr double strip = 0.16;
  auto scene = vtkSmartPointer<vtkRenderer>::New();
  scene->SetViewport(0.0, 0.0, 1.0 - strip, 1.0);
  scene->SetBackground(1.0, 1.0, 1.0);
  scene->AddActor(spheres);
  auto side = vtkSmartPointer<vtkRenderer>::New();
  side->SetViewport(1.0 - strip, 0.0, 1.0, 1.0);
  side->SetBackground(1.0, 1.0, 1.0);
  context.window()->AddRenderer(scene);
  context.window()->AddRenderer(side);

  // The camera, fixed: the whole box seen from the side and a little above, z up.
  const auto& b = extent.bounds;
  const std::array<double, 3> centre{(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  vtkCamera* camera = scene->GetActiveCamera();
  camera->SetFocalPoint(centre.data());
  camera->SetPosition(centre[0] + 1.0, centre[1] + 0.55, centre[2] + 0.4);
  camera->SetViewUp(0.0, 0.0, 1.0);
  camera->SetViewAngle(30.0);
  fitCamera(scene, extent.bounds, 0.92);

  if (walls) {
    // Translucent walls drawn back to front (the camera does not move, so sorting once is
    // enough): correct blending without depth peeling, which would double the drawing time.
    auto wallMapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    wallMapper->SetInputData(backToFront(walls, camera));
    wallMapper->ScalarVisibilityOff();
    auto wallActor = vtkSmartPointer<vtkActor>::New();
    wallActor->SetMapper(wallMapper);
    wallActor->GetProperty()->SetColor(0.8, 0.8, 0.8);
    wallActor->GetProperty()->SetOpacity(0.25);
    wallActor->GetProperty()->EdgeVisibilityOn();
    wallActor->GetProperty()->SetEdgeColor(0.55, 0.55, 0.55);
    scene->AddActor(wallActor);
  }

  auto bar = vtkSmartPointer<vtkScalarBarActor>::New();
  bar->SetLookupTable(colours);
  bar->SetTitle("speed (m/s)");
  bar->SetNumberOfLabels(5);
  bar->SetLabelFormat("%.3g");
  bar->UnconstrainedFontSizeOn();
  bar->SetPosition(0.05, 0.1);
  bar->SetWidth(0.9);
  bar->SetHeight(0.78);
  bar->SetBarRatio(0.3);
  bar->SetVerticalTitleSeparation(static_cast<int>(std::lround(8 * scale)));
  styleText(bar->GetTitleTextProperty(), fontSize);
  bar->GetTitleTextProperty()->BoldOn();
  styleText(bar->GetLabelTextProperty(), fontSize * 5 / 6);
  side->AddActor2D(bar);

  clock->SetTextScaleModeToNone();
  clock->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  clock->SetPosition(0.02, 0.97);
  styleText(clock->GetTextProperty(), fontSize);
  clock->GetTextProperty()->SetVerticalJustificationToTop();
  scene->AddActor2D(clock);

}

FrameScene::FrameScene(const std::filesystem::path& variantDirectory, int width, int height)
    : impl_(std::make_unique<Impl>(variantDirectory, width, height)) {}

FrameScene::~FrameScene() = default;

const std::vector<FrameScene::Frame>& FrameScene::frames() const { return impl_->frames; }

OffscreenContext& FrameScene::context() { return impl_->context; }

void FrameScene::show(std::size_t k) {
  Impl& m = *impl_;
  vtkDataSet* data = readFrame(m.reader, m.speed, m.frames.at(k).file);
  char label[64];
  std::snprintf(label, sizeof label, "t = %.3e s", data->GetFieldData()->GetArray("time")->GetTuple1(0));
  m.clock->SetInput(label);
}

}  // namespace fracviz::render
