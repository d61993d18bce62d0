#include "render/TrajectoryFigure.hpp"

#include "render/OffscreenContext.hpp"
#include "render/ResultTable.hpp"
#include "results/AtomicFile.hpp"
#include "results/CsvNumber.hpp"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCoordinate.h>
#include <vtkCubeAxesActor.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkIdList.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTubeFilter.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace fracviz::render {
namespace {

using Point = std::array<double, 3>;
using Colour = std::array<double, 3>;

// One sphere's path in one variant: its centre at every frame of particles.csv, in file order.
struct Trajectory {
  int id = 0;
  double radius = 0;  // m, from the variant's resolved scene
  std::vector<double> time;
  std::vector<Point> centre;
};

struct VariantTrajectories {
  std::string name;
  std::vector<Trajectory> spheres;  // in the order of the scene's "particles"
};

bool finite(const Point& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

// The spheres of the resolved scene (id, radius), in scene order; a missing id is `i + 1` as in
// docs/scenes.md.
std::vector<Trajectory> spheresOfScene(const FigureVariant& variant) {
  const std::string scene = (variant.directory / "scene.json").string();
  const auto& resolved = variant.resolved;
  if (!resolved.is_object() || !resolved.contains("particles") || !resolved["particles"].is_array() ||
      resolved["particles"].empty())
    throw std::runtime_error(scene + " (variant " + variant.name + "): the resolved scene has no \"particles\"");
  std::vector<Trajectory> spheres;
  const auto& particles = resolved["particles"];
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const auto& particle = particles[i];
    const std::string where = scene + ": particles[" + std::to_string(i) + "]";
    if (!particle.is_object() || !particle.contains("radius") || !particle["radius"].is_number())
      throw std::runtime_error(where + ".radius: missing");
    if (particle.contains("id") && !particle["id"].is_number_integer())
      throw std::runtime_error(where + ".id: not an integer");
    Trajectory sphere;
    sphere.id = particle.contains("id") ? particle["id"].get<int>() : static_cast<int>(i + 1);
    sphere.radius = particle["radius"].get<double>();
    spheres.push_back(std::move(sphere));
  }
  return spheres;
}

// The centre paths of a variant from its particles.csv (time,id,x,y,z,...).
VariantTrajectories readTrajectories(const FigureVariant& variant) {
  const auto file = variant.directory / "particles.csv";
  if (!std::filesystem::exists(file))
    throw std::runtime_error(file.string() + ": missing (variant " + variant.name +
                             "); the trajectories need the sphere positions, written when the scene "
                             "has \"output\": {\"particles\": true}");
  VariantTrajectories result{variant.name, spheresOfScene(variant)};
  std::map<int, std::size_t> indexOfId;
  for (std::size_t i = 0; i < result.spheres.size(); ++i) indexOfId[result.spheres[i].id] = i;

  const auto table = ResultTable::read(file);
  if (table.rows() == 0) throw std::runtime_error(file.string() + ": no rows");
  const auto time = table.numbers("time"), id = table.numbers("id");
  const auto x = table.numbers("x"), y = table.numbers("y"), z = table.numbers("z");
  for (std::size_t row = 0; row < table.rows(); ++row) {
    const bool integral = std::abs(id[row]) < 1e9 && id[row] == std::round(id[row]);  // NaN: false
    const auto found = integral ? indexOfId.find(static_cast<int>(id[row])) : indexOfId.end();
    if (found == indexOfId.end())
      throw std::runtime_error(file.string() + ", row " + std::to_string(row + 1) + ": id " + table.text("id")[row] +
                               " is not a particle of " + (variant.directory / "scene.json").string());
    Trajectory& sphere = result.spheres[found->second];
    sphere.time.push_back(time[row]);
    sphere.centre.push_back({x[row], y[row], z[row]});
  }
  return result;
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

// The numbers of the picture: every point of every path (full precision, written atomically).
void writeCsv(const std::filesystem::path& file, const std::vector<VariantTrajectories>& variants) {
  AtomicFile out(file);
  out.stream() << "variant,id,time,x,y,z\n";
  std::string line;
  for (const auto& variant : variants)
    for (const auto& sphere : variant.spheres)
      for (std::size_t k = 0; k < sphere.time.size(); ++k) {
        line = csvField(variant.name) + ',' + std::to_string(sphere.id);
        for (double value : {sphere.time[k], sphere.centre[k][0], sphere.centre[k][1], sphere.centre[k][2]}) {
          line += ',';
          appendNumber(line, value);
        }
        line += '\n';
        out.stream() << line;
      }
  out.commit();
}

// Ten distinct colours dark enough for text on white (Tableau 10), by the id's rank.
Colour colourOf(std::size_t rank) {
  static constexpr std::array<Colour, 10> palette{{{0.122, 0.467, 0.706}, {1.000, 0.498, 0.055},
                                                   {0.173, 0.627, 0.173}, {0.839, 0.153, 0.157},
                                                   {0.580, 0.404, 0.741}, {0.549, 0.337, 0.294},
                                                   {0.890, 0.467, 0.761}, {0.498, 0.498, 0.498},
                                                   {0.737, 0.741, 0.133}, {0.090, 0.745, 0.812}}};
  return palette[rank % palette.size()];
}

// The box holding every sphere of every variant, start to end.
std::array<double, 6> boundsOf(const std::vector<VariantTrajectories>& variants) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::array<double, 6> bounds{inf, -inf, inf, -inf, inf, -inf};
  for (const auto& variant : variants)
    for (const auto& sphere : variant.spheres)
      for (const auto& c : sphere.centre) {
        if (!finite(c)) continue;
        for (std::size_t a = 0; a < 3; ++a) {
          bounds[2 * a] = std::min(bounds[2 * a], c[a] - sphere.radius);
          bounds[2 * a + 1] = std::max(bounds[2 * a + 1], c[a] + sphere.radius);
        }
      }
  if (!(bounds[0] <= bounds[1])) throw std::runtime_error("the trajectories hold no finite position");
  return bounds;
}

// The cube with the box's centre and its largest side: equal scales, equal ticks on the axes.
std::array<double, 6> cubeAround(const std::array<double, 6>& box) {
  const double side = std::max({box[1] - box[0], box[3] - box[2], box[5] - box[4]});
  std::array<double, 6> cube{};
  for (std::size_t a = 0; a < 3; ++a) {
    const double middle = (box[2 * a] + box[2 * a + 1]) / 2;
    cube[2 * a] = middle - side / 2;
    cube[2 * a + 1] = middle + side / 2;
  }
  return cube;
}

vtkSmartPointer<vtkActor> actorOf(vtkAlgorithm* source, const Colour& colour, double opacity) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputConnection(source->GetOutputPort());
  mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(colour[0], colour[1], colour[2]);
  actor->GetProperty()->SetOpacity(opacity);
  actor->GetProperty()->SetSpecular(0.3);
  actor->GetProperty()->SetSpecularPower(30);
  return actor;
}

vtkSmartPointer<vtkActor> sphereActor(const Point& centre, double radius, const Colour& colour, double opacity) {
  auto sphere = vtkSmartPointer<vtkSphereSource>::New();
  sphere->SetCenter(centre[0], centre[1], centre[2]);
  sphere->SetRadius(radius);
  sphere->SetThetaResolution(48);
  sphere->SetPhiResolution(32);
  return actorOf(sphere, colour, opacity);
}

// A tube along the centre path (repeated points, a sphere at rest, are dropped: the tube filter
// cannot orient a segment of zero length). Null when the sphere never moved.
vtkSmartPointer<vtkActor> tubeActor(const Trajectory& sphere, const Colour& colour, double tubeRadius) {
  auto points = vtkSmartPointer<vtkPoints>::New();
  auto ids = vtkSmartPointer<vtkIdList>::New();
  for (const auto& c : sphere.centre) {
    if (!finite(c)) continue;
    if (points->GetNumberOfPoints() > 0) {
      double last[3];
      points->GetPoint(points->GetNumberOfPoints() - 1, last);
      if (std::hypot(c[0] - last[0], c[1] - last[1], c[2] - last[2]) < 1e-3 * tubeRadius) continue;
    }
    ids->InsertNextId(points->InsertNextPoint(c.data()));
  }
  if (points->GetNumberOfPoints() < 2) return nullptr;
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  lines->InsertNextCell(ids);
  auto path = vtkSmartPointer<vtkPolyData>::New();
  path->SetPoints(points);
  path->SetLines(lines);
  auto tube = vtkSmartPointer<vtkTubeFilter>::New();
  tube->SetInputData(path);
  tube->SetRadius(tubeRadius);
  tube->SetNumberOfSides(16);
  tube->CappingOn();
  return actorOf(tube, colour, 1.0);
}

void styleText(vtkTextProperty* text, int size, const Colour& colour, bool bold) {
  text->SetFontFamilyToArial();
  text->SetFontSize(size);
  text->SetColor(colour[0], colour[1], colour[2]);
  text->SetBold(bold);
  text->ShadowOff();
  text->ItalicOff();
}

// Cube axes around the common box, in metres, dark on white, grid lines on the far faces.
vtkSmartPointer<vtkCubeAxesActor> axesOf(const std::array<double, 6>& bounds, vtkCamera* camera, double screenSize) {
  auto axes = vtkSmartPointer<vtkCubeAxesActor>::New();
  axes->SetBounds(bounds.data());
  axes->SetCamera(camera);
  axes->SetXTitle("x (m)");
  axes->SetYTitle("y (m)");
  axes->SetZTitle("z (m)");
  axes->SetXLabelFormat("%.2f");
  axes->SetYLabelFormat("%.2f");
  axes->SetZLabelFormat("%.2f");
  axes->SetLabelScaling(false, 0, 0, 0);  // plain metres, no "x 10^-2" in the titles
  axes->SetFlyModeToOuterEdges();
  // Titles and labels as textured 3D text (FreeType, the text properties' font); 2D mode would
  // place them in window pixels and so lose them in every viewport but the leftmost (VTK 9.1).
  axes->SetUseTextActor3D(1);
  axes->SetScreenSize(screenSize);  // VTK's default: 10, with offsets of 20
  axes->SetLabelOffset(2 * screenSize);
  axes->SetTitleOffset(2 * screenSize);
  axes->SetEnableDistanceLOD(0);  // every title and label, however it faces the camera
  axes->SetEnableViewAngleLOD(0);
  axes->SetTickLocationToOutside();
  axes->SetGridLineLocation(vtkCubeAxesActor::VTK_GRID_LINES_FURTHEST);
  axes->DrawXGridlinesOn();
  axes->DrawYGridlinesOn();
  axes->DrawZGridlinesOn();
  axes->XAxisMinorTickVisibilityOff();
  axes->YAxisMinorTickVisibilityOff();
  axes->ZAxisMinorTickVisibilityOff();
  // The text's size on screen follows the screen size above; its font size only sets how finely
  // the text is drawn before it is scaled: large, so that it stays crisp and dark.
  const Colour ink{0.1, 0.1, 0.1}, line{0.35, 0.35, 0.35}, grid{0.85, 0.85, 0.85};
  for (int a = 0; a < 3; ++a) {
    styleText(axes->GetTitleTextProperty(a), 48, ink, true);
    styleText(axes->GetLabelTextProperty(a), 48, ink, false);
  }
  for (vtkProperty* p : {axes->GetXAxesLinesProperty(), axes->GetYAxesLinesProperty(), axes->GetZAxesLinesProperty()})
    p->SetColor(line[0], line[1], line[2]);
  for (vtkProperty* p :
       {axes->GetXAxesGridlinesProperty(), axes->GetYAxesGridlinesProperty(), axes->GetZAxesGridlinesProperty()})
    p->SetColor(grid[0], grid[1], grid[2]);
  return axes;
}

Point normalised(const Point& p) {
  const double length = std::hypot(p[0], p[1], p[2]);
  return {p[0] / length, p[1] / length, p[2] / length};
}
double dot(const Point& a, const Point& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Point cross(const Point& a, const Point& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// Room around the box's picture, in fractions of the viewport: the axes' labels and titles.
struct Margins {
  double left, right, bottom, top;
};

// How the panels see the scene: a parallel projection, so that a metre is the same number of
// pixels everywhere and the camera plane's axes (right, up) give pixel offsets exactly.
struct View {
  Point right, up;
  double pixelsPerMetre;
};

// Points a parallel-projection camera at the box from the direction `towards` (scene to eye),
// z up, and frames it: the box's picture as large as fits inside the margins of a viewport of
// `pixels` (width, height), centred between them.
View frameBox(vtkCamera* camera, const std::array<double, 6>& box, const Point& towards,
              const std::array<double, 2>& pixels, const Margins& margins) {
  const Point back = normalised(towards);
  const Point up = normalised({-back[2] * back[0], -back[2] * back[1], 1.0 - back[2] * back[2]});  // z minus its part along back
  const Point right = cross(up, back);
  const Point centre{(box[0] + box[1]) / 2, (box[2] + box[3]) / 2, (box[4] + box[5]) / 2};
  constexpr double inf = std::numeric_limits<double>::infinity();
  double uMin = inf, uMax = -inf, wMin = inf, wMax = -inf;  // the corners along right and up
  for (int corner = 0; corner < 8; ++corner) {
    const Point d{box[corner & 1] - centre[0], box[2 + ((corner >> 1) & 1)] - centre[1],
                  box[4 + ((corner >> 2) & 1)] - centre[2]};
    uMin = std::min(uMin, dot(d, right));
    uMax = std::max(uMax, dot(d, right));
    wMin = std::min(wMin, dot(d, up));
    wMax = std::max(wMax, dot(d, up));
  }
  // The parallel scale is half the viewport's height in metres.
  const double aspect = pixels[0] / pixels[1];
  const double scale = std::max((uMax - uMin) / (2 * aspect * (1 - margins.left - margins.right)),
                                (wMax - wMin) / (2 * (1 - margins.bottom - margins.top)));
  const double u = (uMin + uMax) / 2 - (margins.left - margins.right) * scale * aspect;
  const double w = (wMin + wMax) / 2 - (margins.bottom - margins.top) * scale;
  const Point focal{centre[0] + u * right[0] + w * up[0], centre[1] + u * right[1] + w * up[1],
                    centre[2] + u * right[2] + w * up[2]};
  const double distance = 4.0 * std::hypot(box[1] - box[0], box[3] - box[2], box[5] - box[4]);
  camera->ParallelProjectionOn();
  camera->SetFocalPoint(focal[0], focal[1], focal[2]);
  camera->SetPosition(focal[0] + distance * back[0], focal[1] + distance * back[1], focal[2] + distance * back[2]);
  camera->SetViewUp(up[0], up[1], up[2]);
  camera->SetParallelScale(scale);
  camera->SetClippingRange(distance / 4, 7 * distance / 4);  // the box, its axes and their labels
  return {right, up, pixels[1] / (2 * scale)};
}

// Text at a fixed place of a viewport (x, y as fractions of it), centred horizontally.
vtkSmartPointer<vtkTextActor> textAt(const std::string& text, double x, double y, int size, bool bold,
                                     int verticalJustification) {
  auto actor = vtkSmartPointer<vtkTextActor>::New();
  actor->SetInput(text.c_str());
  actor->SetTextScaleModeToNone();
  actor->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  actor->SetPosition(x, y);
  styleText(actor->GetTextProperty(), size, {0.0, 0.0, 0.0}, bold);
  actor->GetTextProperty()->SetJustificationToCentered();
  actor->GetTextProperty()->SetVerticalJustification(verticalJustification);
  return actor;
}

// The id of each sphere next to its start, just outside the sphere's picture, where it covers
// nothing else: of eight places around the start, tried from the side away from the middle of
// all starts (where the spheres crowd), the first clear of every sphere, path and label already
// placed, else the clearest. On a white patch, legible where a path still crosses it.
std::vector<vtkSmartPointer<vtkTextActor>> idLabels(const std::vector<Trajectory>& spheres, const View& view,
                                                    const std::map<int, std::size_t>& rankOfId, int size,
                                                    double tubeRadius) {
  struct Disc {
    double u, w, radius;  // pixels, in the camera plane
  };
  const auto onScreen = [&](const Point& p, double radius) {
    return Disc{dot(p, view.right) * view.pixelsPerMetre, dot(p, view.up) * view.pixelsPerMetre,
                radius * view.pixelsPerMetre};
  };
  std::vector<Disc> taken;  // what a label must not cover
  std::vector<std::pair<const Trajectory*, Point>> starts;
  for (const auto& sphere : spheres) {
    const auto first = std::find_if(sphere.centre.begin(), sphere.centre.end(), finite);
    const auto last = std::find_if(sphere.centre.rbegin(), sphere.centre.rend(), finite);
    if (first == sphere.centre.end()) continue;
    starts.emplace_back(&sphere, *first);
    taken.push_back(onScreen(*first, sphere.radius));
    taken.push_back(onScreen(*last, sphere.radius));
    for (const auto& c : sphere.centre)
      if (finite(c)) taken.push_back(onScreen(c, tubeRadius));
  }
  double uMiddle = 0, wMiddle = 0;
  for (const auto& [sphere, start] : starts) {
    uMiddle += onScreen(start, 0).u / static_cast<double>(starts.size());
    wMiddle += onScreen(start, 0).w / static_cast<double>(starts.size());
  }
  const double labelRadius = 0.6 * size;
  std::vector<vtkSmartPointer<vtkTextActor>> labels;
  for (const auto& [sphere, start] : starts) {
    const Disc centre = onScreen(start, sphere->radius);
    const double outward = std::atan2(centre.w - wMiddle, centre.u - uMiddle);
    const double reach = centre.radius + 0.8 * size;
    double bestClearance = -std::numeric_limits<double>::infinity(), bestU = 0, bestW = 0;
    for (int k = 0; k < 8; ++k) {  // 0, +45, -45, +90, -90, ... degrees from outward
      const double angle = outward + (k % 2 == 1 ? 1 : -1) * ((k + 1) / 2) * (std::numbers::pi / 4);
      const double u = centre.u + reach * std::cos(angle), w = centre.w + reach * std::sin(angle);
      double clearance = std::numeric_limits<double>::infinity();
      for (const auto& d : taken) clearance = std::min(clearance, std::hypot(u - d.u, w - d.w) - d.radius - labelRadius);
      if (clearance > bestClearance) {
        bestClearance = clearance;
        bestU = u;
        bestW = w;
      }
      if (clearance >= 0) break;
    }
    taken.push_back({bestU, bestW, labelRadius});
    // Back to the world: the start moved in the camera plane by the chosen offset.
    const double du = (bestU - centre.u) / view.pixelsPerMetre, dw = (bestW - centre.w) / view.pixelsPerMetre;
    auto label = vtkSmartPointer<vtkTextActor>::New();
    label->SetInput(std::to_string(sphere->id).c_str());
    label->SetTextScaleModeToNone();
    label->GetPositionCoordinate()->SetCoordinateSystemToWorld();
    label->GetPositionCoordinate()->SetValue(start[0] + du * view.right[0] + dw * view.up[0],
                                             start[1] + du * view.right[1] + dw * view.up[1],
                                             start[2] + du * view.right[2] + dw * view.up[2]);
    vtkTextProperty* text = label->GetTextProperty();
    styleText(text, size, colourOf(rankOfId.at(sphere->id)), true);
    text->SetJustificationToCentered();
    text->SetVerticalJustificationToCentered();
    text->SetBackgroundColor(1.0, 1.0, 1.0);
    text->SetBackgroundOpacity(0.8);
    labels.push_back(label);
  }
  return labels;
}

}  // namespace

void drawTrajectories(const FigureRequest& request) {
  if (request.variants.empty()) throw std::runtime_error(request.name + ": no variant to draw");
  std::vector<VariantTrajectories> variants;
  for (const auto& variant : request.variants) variants.push_back(readTrajectories(variant));

  // One colour per id, the same in every panel: by the id's rank over all variants.
  std::map<int, std::size_t> rankOfId;
  for (const auto& variant : variants)
    for (const auto& sphere : variant.spheres) rankOfId.emplace(sphere.id, 0);
  std::size_t rank = 0;
  for (auto& [id, r] : rankOfId) r = rank++;

  const auto bounds = boundsOf(variants);
  const double diagonal = std::hypot(bounds[1] - bounds[0], bounds[3] - bounds[2], bounds[5] - bounds[4]);
  const double tubeRadius = 0.0035 * diagonal;
  const double scale = request.height / 900.0;  // fonts follow the picture's height
  const auto pixels = [&](double size) { return std::max(10, static_cast<int>(std::lround(size * scale))); };
  const int titleSize = pixels(34), panelTitleSize = pixels(28), labelSize = pixels(24);

  OffscreenContext context(request.width, request.height);
  vtkGenericOpenGLRenderWindow* window = context.window();
  window->SetAlphaBitPlanes(1);  // depth peeling: the translucent start spheres

  // The title band on top (the figure's title, under it each panel's), the panels below it.
  const double n = static_cast<double>(variants.size());
  const double band = std::min(0.3, 110.0 * scale / request.height);
  auto titles = vtkSmartPointer<vtkRenderer>::New();
  titles->SetViewport(0.0, 1.0 - band, 1.0, 1.0);
  titles->SetBackground(1.0, 1.0, 1.0);
  titles->AddActor2D(textAt("Fig. 6: trajectories of the five particles", 0.5, 0.95, titleSize, true, VTK_TEXT_TOP));
  for (std::size_t v = 0; v < variants.size(); ++v)
    titles->AddActor2D(textAt(variants[v].name, (static_cast<double>(v) + 0.5) / n, 0.05, panelTitleSize, true,
                              VTK_TEXT_BOTTOM));
  window->AddRenderer(titles);

  // One camera for every panel, on a cube around all the paths (equal scales and ticks on the
  // three axes), looking mostly along -x (the paths run near the y-z plane) from a little to the
  // side and above; the axes' labels are left and below.
  const auto axesBox = cubeAround(bounds);
  auto camera = vtkSmartPointer<vtkCamera>::New();
  const View view = frameBox(camera, axesBox, {1.0, 0.6, 0.35}, {request.width / n, (1.0 - band) * request.height},
                             {0.15, 0.06, 0.12, 0.02});

  for (std::size_t v = 0; v < variants.size(); ++v) {
    auto panel = vtkSmartPointer<vtkRenderer>::New();
    panel->SetViewport(static_cast<double>(v) / n, 0.0, static_cast<double>(v + 1) / n, 1.0 - band);
    panel->SetBackground(1.0, 1.0, 1.0);
    panel->SetActiveCamera(camera);
    panel->SetUseDepthPeeling(1);
    panel->SetMaximumNumberOfPeels(8);
    for (const auto& sphere : variants[v].spheres) {
      const Colour colour = colourOf(rankOfId.at(sphere.id));
      if (auto tube = tubeActor(sphere, colour, tubeRadius)) panel->AddActor(tube);
      const auto first = std::find_if(sphere.centre.begin(), sphere.centre.end(), finite);
      const auto last = std::find_if(sphere.centre.rbegin(), sphere.centre.rend(), finite);
      if (first == sphere.centre.end()) continue;
      panel->AddActor(sphereActor(*first, sphere.radius, colour, 0.3));
      panel->AddActor(sphereActor(*last, sphere.radius, colour, 1.0));
    }
    for (const auto& label : idLabels(variants[v].spheres, view, rankOfId, labelSize, tubeRadius)) panel->AddActor2D(label);
    panel->AddActor(axesOf(axesBox, camera, 7.0 * scale));
    window->AddRenderer(panel);
  }

  if (request.png.has_parent_path()) std::filesystem::create_directories(request.png.parent_path());
  context.writePng(request.png);
  writeCsv(request.csv, variants);
}

}  // namespace fracviz::render
