// The 3D outputs (docs/output-format.md): a short run of tests/scenes/box3d.json by the fracviz
// binary, read back with VTK's readers and the HDF5 C API and compared with the engine's state at
// the same frames (an in-process run of the same scene), plus the pieces: the frame schedule,
// the wall quads, the scene keys that switch the outputs.
#include "results/FrameSchedule.hpp"
#include "render/RunPlots.hpp"
#include "results/PvdCollection.hpp"
#include "results/WallQuad.hpp"
#include "scene/SceneLoader.hpp"
#include "scene/WorldBuilder.hpp"
#include "TempDir.hpp"
#include "FigureData.hpp"
#include "VtkReadBack.hpp"

#include <catch2/catch.hpp>
#include <hdf5.h>
#include <nlohmann/json.hpp>
#include <vtkCellArray.h>
#include <vtkType.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLPolyDataReader.h>

#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using fracviz::CommitKind;
using fracviz::FrameSchedule;
using fracviz::Vec3;
using fracviz_test::arrayOf;
using fracviz_test::pointOf;
using fracviz_test::readPolyData;
using fracviz_test::readUnstructuredGrid;
using fracviz_test::tupleOf;

namespace {

const fs::path sourceDir = FRACVIZ_SOURCE_DIR;
const fs::path testScene = sourceDir / "tests" / "scenes" / "box3d.json";

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A shell word (no single quotes in test paths).
std::string quoted(const fs::path& p) { return std::string(1, '\'').append(p.string()).append(1, '\''); }

// Runs fracviz quietly with SCENE -o OUT and `options`; the exit code.
int runFracviz(const fs::path& scene, const fs::path& out, const std::string& options = "") {
  const std::string command = quoted(FRACVIZ_EXE) + ' ' + quoted(scene) + " -q -o " + quoted(out) + ' ' + options +
                              " >/dev/null 2>&1 </dev/null";
  const int status = std::system(command.c_str());
  return status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// ---- the engine's state at the frames, from an in-process run ---------------------------------

struct ContactState {
  Vec3 from, to;  // centre i; centre j or the wall contact point
  Vec3 normalForce;  // on the first body
  double overlap = 0;
};

struct Frame {
  double time = 0;
  Eigen::Matrix3Xd position, velocity, omega, force, torque;
  std::vector<int> contacts;
  std::map<int, ContactState> active;  // by collision id
};

struct Reference {
  fracviz::RunSpec run;
  std::vector<Frame> frames;
  fracviz::CollisionLog log;
};

Frame snapshot(const fracviz::World& w) {
  Frame f;
  const auto n = static_cast<Eigen::Index>(w.spheres().size());
  f.time = w.time();
  f.position = w.state().position;
  f.velocity = w.state().velocity;
  f.omega = w.state().omega;
  f.force = Eigen::Matrix3Xd::Zero(3, n);
  f.torque = Eigen::Matrix3Xd::Zero(3, n);
  f.contacts.assign(static_cast<std::size_t>(n), 0);
  // Independently of World::contactForce: the sum of -R n on i and +R n on j (docs/physics.md).
  for (const fracviz::ActiveCollision& c : w.active()) {
    const Vec3 onI = -c.force * c.geometry.normal;
    f.force.col(c.i) += onI;
    ++f.contacts[static_cast<std::size_t>(c.i)];
    if (!c.record.withWall) {
      f.force.col(c.j) -= onI;
      ++f.contacts[static_cast<std::size_t>(c.j)];
    }
    ContactState s;
    s.from = w.state().position.col(c.i);
    s.to = c.record.withWall ? c.geometry.point : Vec3(w.state().position.col(c.j));
    s.normalForce = onI;
    s.overlap = c.geometry.overlap;
    f.active[c.record.id] = s;
  }
  for (Eigen::Index k = 0; k < n; ++k) f.torque.col(k) = w.contactTorque(static_cast<int>(k));
  return f;
}

Reference referenceRun(const fs::path& sceneFile) {
  Reference ref;
  ref.run = fracviz::loadScene(sceneFile).runs.at(0);
  const fracviz::RunSpec& run = ref.run;
  auto world = fracviz::buildWorld(run);
  FrameSchedule schedule(run.every, run.everyTime, run.eventFrames);
  world->setObserver([&](const fracviz::World& w, CommitKind kind) {
    if (schedule.isFrame(w.time(), kind)) ref.frames.push_back(snapshot(w));
  });
  if (schedule.isFrame(world->time(), CommitKind::Start)) ref.frames.push_back(snapshot(*world));
  world->advanceTo(run.duration);
  if (schedule.finalStateMissing()) ref.frames.push_back(snapshot(*world));
  world->finish();
  ref.log = world->log();
  std::sort(ref.log.begin(), ref.log.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return ref;
}

// ---- reading back -----------------------------------------------------------------------------

bool close(const Vec3& a, const Vec3& b, double tolerance) { return (a - b).norm() <= tolerance; }

struct H5Data {
  std::vector<hsize_t> dims, maxDims;
  std::vector<double> values;
};

H5Data readDoubles(hid_t file, const char* path) {
  INFO("dataset " << path);
  H5Data out;
  const hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t space = H5Dget_space(d);
  const int rank = H5Sget_simple_extent_ndims(space);
  out.dims.resize(static_cast<std::size_t>(rank));
  out.maxDims.resize(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space, out.dims.data(), out.maxDims.data());
  hsize_t n = 1;
  for (hsize_t x : out.dims) n *= x;
  out.values.resize(n);
  if (n > 0) REQUIRE(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data()) >= 0);
  H5Sclose(space);
  H5Dclose(d);
  return out;
}

std::vector<int> readInts(hid_t file, const char* path) {
  const hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t space = H5Dget_space(d);
  std::vector<int> out(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  if (!out.empty()) REQUIRE(H5Dread(d, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) >= 0);
  H5Sclose(space);
  H5Dclose(d);
  return out;
}

std::string readTextAttribute(hid_t object, const char* name) {
  INFO("attribute " << name);
  const hid_t a = H5Aopen(object, name, H5P_DEFAULT);
  REQUIRE(a >= 0);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  char* text = nullptr;
  REQUIRE(H5Aread(a, type, &text) >= 0);
  std::string out = text ? text : "";
  const hid_t space = H5Aget_space(a);
  H5Dvlen_reclaim(type, space, H5P_DEFAULT, &text);
  H5Sclose(space);
  H5Tclose(type);
  H5Aclose(a);
  return out;
}

template <class T>
T readAttribute(hid_t object, const char* name, hid_t memType) {
  INFO("attribute " << name);
  const hid_t a = H5Aopen(object, name, H5P_DEFAULT);
  REQUIRE(a >= 0);
  T value{};
  REQUIRE(H5Aread(a, memType, &value) >= 0);
  H5Aclose(a);
  return value;
}

// One row of run.h5's /frames/contacts.
struct H5Contact {
  int first = 0, second = 0, collisionId = 0, frictionState = 0;
  bool withWall = false;
  Vec3 normalForce, tangentialForce;
  double overlap = 0;
};

struct H5Contacts {
  std::vector<std::size_t> perFrame;  // /frames/contact_count
  std::vector<H5Contact> rows;
  std::size_t empty = 0, several = 0, walls = 0;  // frames without a contact, with two or more; wall contacts
};

// run.h5's contacts in the variant folder `dir`, checked frame by frame against its
// contacts_NNNNNN.vtp: the counts slice the contact rows, and each row is the file's line cell of
// the same place: its collision id, forces, overlap, friction state, and its pair at the line's ends
// (the first sphere's centre in /frames/position; the second's, or for a wall the contact point).
H5Contacts checkContactsAgainstVtp(const fs::path& dir) {
  H5Contacts out;
  const hid_t file = H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  const std::vector<int> counts = readInts(file, "/frames/contact_count");
  const std::vector<int> first = readInts(file, "/frames/contacts/first");
  const std::vector<int> second = readInts(file, "/frames/contacts/second");
  const std::vector<int> withWall = readInts(file, "/frames/contacts/with_wall");
  const std::vector<int> friction = readInts(file, "/frames/contacts/friction_state");
  const std::vector<int> collision = readInts(file, "/frames/contacts/collision_id");
  const H5Data point = readDoubles(file, "/frames/contacts/point");
  const H5Data normal = readDoubles(file, "/frames/contacts/normal_force");
  const H5Data tangential = readDoubles(file, "/frames/contacts/tangential_force");
  const H5Data overlap = readDoubles(file, "/frames/contacts/overlap");
  const H5Data position = readDoubles(file, "/frames/position");
  const std::vector<int> sphereIds = readInts(file, "/particles/id");
  const std::vector<int> wallIds = readInts(file, "/walls/id");
  const hid_t countSpace = H5Dopen2(file, "/frames/contact_count", H5P_DEFAULT);
  CHECK(readTextAttribute(countSpace, "units") == "1");
  H5Dclose(countSpace);
  for (const char* path : {"/frames/contacts/normal_force", "/frames/contacts/tangential_force", "/frames/contacts/point",
                           "/frames/contacts/overlap"}) {
    const hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
    CHECK(readTextAttribute(d, "units") == (std::string(path).ends_with("force") ? "N" : "m"));
    CHECK(!readTextAttribute(d, "description").empty());
    H5Dclose(d);
  }
  for (const char* path : {"/frames/contacts/first", "/frames/contacts/second", "/frames/contacts/collision_id",
                           "/frames/contacts/friction_state"}) {
    const hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
    CHECK(H5Aexists(d, "units") == 0);  // an id or a state has no unit
    CHECK(!readTextAttribute(d, "description").empty());
    H5Dclose(d);
  }
  H5Fclose(file);

  const std::size_t frameCount = position.dims.at(0), n = sphereIds.size();
  REQUIRE(counts.size() == frameCount);
  const auto rows = static_cast<std::size_t>(std::accumulate(counts.begin(), counts.end(), std::int64_t{0}));
  for (const std::vector<int>* column : {&first, &second, &withWall, &friction, &collision}) REQUIRE(column->size() == rows);
  for (const H5Data* vectors : {&point, &normal, &tangential}) {
    REQUIRE(vectors->dims == std::vector<hsize_t>{rows, 3});
    CHECK(vectors->maxDims == std::vector<hsize_t>{H5S_UNLIMITED, 3});
  }
  REQUIRE(overlap.dims == std::vector<hsize_t>{rows});
  std::map<int, std::size_t> row;  // a sphere id's row of /frames/position
  for (std::size_t i = 0; i < n; ++i) row[sphereIds[i]] = i;
  const auto centre = [&](std::size_t frame, int id) {
    REQUIRE(row.count(id) == 1);
    return Vec3(&position.values[(frame * n + row.at(id)) * 3]);
  };

  std::size_t offset = 0;
  vtkNew<vtkIdList> ends;
  for (std::size_t k = 0; k < frameCount; ++k) {
    INFO("frame " << k);
    const auto c = readPolyData(dir / "frames" / fracviz::frameFileName("contacts", k));
    const auto frameContacts = static_cast<std::size_t>(counts[k]);
    REQUIRE(c->GetNumberOfLines() == static_cast<vtkIdType>(frameContacts));
    out.perFrame.push_back(frameContacts);
    out.empty += frameContacts == 0;
    out.several += frameContacts >= 2;
    vtkCellData* cd = c->GetCellData();
    for (std::size_t q = 0; q < frameContacts; ++q) {
      const std::size_t r = offset + q;
      const auto cell = static_cast<vtkIdType>(q);
      INFO("contact " << q << ", row " << r);
      H5Contact h;
      h.first = first[r];
      h.second = second[r];
      REQUIRE((withWall[r] == 0 || withWall[r] == 1));
      h.withWall = withWall[r] == 1;
      h.collisionId = collision[r];
      h.frictionState = friction[r];
      h.normalForce = Vec3(&normal.values[3 * r]);
      h.tangentialForce = Vec3(&tangential.values[3 * r]);
      h.overlap = overlap.values[r];
      CHECK(h.collisionId == static_cast<int>(arrayOf(cd, "collision_id")->GetTuple1(cell)));
      CHECK(h.normalForce == tupleOf(arrayOf(cd, "normal_force"), cell));
      CHECK(h.tangentialForce == tupleOf(arrayOf(cd, "tangential_force"), cell));
      CHECK(h.overlap == arrayOf(cd, "overlap")->GetTuple1(cell));
      CHECK(h.overlap >= 0);
      CHECK(h.frictionState == static_cast<int>(arrayOf(cd, "friction_state")->GetTuple1(cell)));
      c->GetCellPoints(cell, ends);
      REQUIRE(ends->GetNumberOfIds() == 2);
      const Vec3 x = centre(k, h.first);
      CHECK(pointOf(c, ends->GetId(0)) == x);
      if (h.withWall) {
        ++out.walls;
        CHECK(std::count(wallIds.begin(), wallIds.end(), h.second) == 1);
        CHECK(pointOf(c, ends->GetId(1)) == Vec3(&point.values[3 * r]));
      } else {
        const Vec3 y = centre(k, h.second);
        CHECK(pointOf(c, ends->GetId(1)) == y);
        // The contact point lies between the centres (on their plane of intersection).
        CHECK((Vec3(&point.values[3 * r]) - x).dot(y - x) > 0);
        CHECK((Vec3(&point.values[3 * r]) - y).dot(x - y) > 0);
      }
      out.rows.push_back(h);
    }
    offset += frameContacts;
  }
  CHECK(offset == rows);
  return out;
}

// The frames listed by a .pvd, as (time, file), parsed by VTK's own XML parser.
std::vector<std::pair<double, std::string>> readPvd(const fs::path& file) {
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(file.c_str());
  INFO(file.string());
  REQUIRE(parser->Parse() == 1);
  vtkXMLDataElement* root = parser->GetRootElement();
  REQUIRE(root != nullptr);
  CHECK(std::string(root->GetName()) == "VTKFile");
  CHECK(std::string(root->GetAttribute("type")) == "Collection");
  vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
  REQUIRE(collection != nullptr);
  std::vector<std::pair<double, std::string>> frames;
  for (int k = 0; k < collection->GetNumberOfNestedElements(); ++k) {
    vtkXMLDataElement* e = collection->GetNestedElement(k);
    REQUIRE(std::string(e->GetName()) == "DataSet");
    frames.emplace_back(std::strtod(e->GetAttribute("timestep"), nullptr), e->GetAttribute("file"));
  }
  return frames;
}

// Every array of `expected` is in `actual` with the same type, shape and values, bit for bit, and
// nothing else is.
void checkSameArrays(vtkFieldData* expected, vtkFieldData* actual) {
  REQUIRE(actual->GetNumberOfArrays() == expected->GetNumberOfArrays());
  for (int a = 0; a < expected->GetNumberOfArrays(); ++a) {
    vtkDataArray* e = expected->GetArray(a);
    INFO("array " << e->GetName());
    vtkDataArray* g = arrayOf(actual, e->GetName());
    CHECK(g->GetDataType() == e->GetDataType());
    REQUIRE(g->GetNumberOfComponents() == e->GetNumberOfComponents());
    REQUIRE(g->GetNumberOfTuples() == e->GetNumberOfTuples());
    for (vtkIdType t = 0; t < e->GetNumberOfTuples(); ++t)
      for (int c = 0; c < e->GetNumberOfComponents(); ++c) CHECK(g->GetComponent(t, c) == e->GetComponent(t, c));
  }
}

// Cell `q` of `grid` is of `type` and has the points of cell `q` of `data`, coordinates bit for bit.
void checkSameCell(vtkPolyData* data, vtkUnstructuredGrid* grid, vtkIdType q, int type) {
  CHECK(grid->GetCellType(q) == type);
  vtkNew<vtkIdList> expected, actual;
  data->GetCellPoints(q, expected);
  grid->GetCellPoints(q, actual);
  REQUIRE(actual->GetNumberOfIds() == expected->GetNumberOfIds());
  for (vtkIdType k = 0; k < expected->GetNumberOfIds(); ++k)
    CHECK((pointOf(grid, actual->GetId(k)) - pointOf(data, expected->GetId(k))).norm() == 0);
}

}  // namespace

TEST_CASE("frame schedule: start, every N steps, events, and the final state", "[output][schedule]") {
  SECTION("every 3 steps with events") {
    FrameSchedule s(3, 0, true);
    CHECK(s.isFrame(0, CommitKind::Start));
    CHECK_FALSE(s.isFrame(1, CommitKind::Step));
    CHECK_FALSE(s.isFrame(2, CommitKind::Step));
    CHECK(s.isFrame(2.5, CommitKind::Event));  // an event is a frame and is not a step
    CHECK(s.isFrame(3, CommitKind::Step));
    CHECK_FALSE(s.isFrame(4, CommitKind::Step));
    CHECK(s.finalStateMissing());
    CHECK_FALSE(s.isFrame(5, CommitKind::Step));
    CHECK(s.isFrame(6, CommitKind::Step));
    CHECK_FALSE(s.finalStateMissing());
  }
  SECTION("events off") {
    FrameSchedule s(1, 0, false);
    CHECK(s.isFrame(0, CommitKind::Start));
    CHECK_FALSE(s.isFrame(0.5, CommitKind::Event));
    CHECK(s.isFrame(1, CommitKind::Step));
  }
  SECTION("every T seconds: the first step at or after each multiple, within round-off") {
    FrameSchedule s(1, 1e-3, false);
    CHECK(s.isFrame(0, CommitKind::Start));
    int frames = 0;
    double t = 0;
    std::vector<double> at;
    for (int k = 1; k <= 3000; ++k) {  // steps of 3e-6 s accumulated as sums (round-off)
      t += 3e-6;
      if (s.isFrame(t, CommitKind::Step)) {
        ++frames;
        at.push_back(t);
      }
    }
    REQUIRE(frames == 9);  // 9e-3 s in steps of 3e-6 s: 1e-3 is not a multiple of 3e-6
    CHECK(at[0] == Approx(1.002e-3).margin(1e-12));  // 334 steps
    CHECK(at[1] == Approx(2.001e-3).margin(1e-12));  // 667 steps
    CHECK(at[2] == Approx(3.0e-3).margin(1e-12));    // 1000 steps: reached within round-off
  }
}

TEST_CASE("wall quads lie in their planes, face the free side and frame the scene", "[output][walls]") {
  Eigen::Matrix3Xd x(3, 2);
  x << 0.0, 0.01, 0.0, 0.02, 0.005, 0.005;
  const std::vector<fracviz::Sphere> spheres{fracviz::Sphere::solid(1, 0.003, 1e-5), fracviz::Sphere::solid(2, 0.002, 1e-5)};
  const fracviz::Wall tilted{7, Vec3(0, 0, -0.01), Vec3(0.3, -0.2, 1).normalized()};
  const fracviz::Wall side{8, Vec3(0.05, 0, 0), Vec3(-1, 0, 0)};
  const fracviz::Box box = fracviz::frameBox(x, spheres, {tilted, side});
  CHECK(box.low.x() < -0.003);
  CHECK(box.high.x() > 0.05);
  for (const fracviz::Wall& wall : {tilted, side}) {
    const auto q = fracviz::wallQuad(wall, box);
    const Vec3 normal = (q[1] - q[0]).cross(q[2] - q[1]).normalized();
    CHECK((normal - wall.normal).norm() < 1e-12);
    for (const Vec3& c : q) CHECK(std::abs(wall.distance(c)) < 1e-12);
    const Vec3 u = q[1] - q[0], v = q[3] - q[0];
    CHECK(std::abs(u.dot(v)) < 1e-12 * u.norm() * v.norm());  // a rectangle
    for (Eigen::Index k = 0; k < 2; ++k) {  // every sphere centre projects inside the quad
      const Vec3 p = Vec3(x.col(k)) - q[0];
      const double s = p.dot(u) / u.squaredNorm(), t = p.dot(v) / v.squaredNorm();
      CHECK(s > 0);
      CHECK(s < 1);
      CHECK(t > 0);
      CHECK(t < 1);
    }
  }
}

TEST_CASE("pvd collections list every frame with its time at full precision", "[output][pvd]") {
  TempDir tmp;
  CHECK(fracviz::frameFileName("particles", 42) == "particles_000042.vtp");
  CHECK(fracviz::frameFileName("contacts", 1234567) == "contacts_1234567.vtp");
  const std::vector<double> times{0, 1.0 / 3.0, 2e-6};
  fracviz::writePvd(tmp.path() / "p.pvd", "particles", times);
  const auto frames = readPvd(tmp.path() / "p.pvd");
  REQUIRE(frames.size() == 3);
  CHECK(frames[1].first == 1.0 / 3.0);  // round-trips exactly
  CHECK(frames[2].second == "particles_000002.vtp");
  CHECK_FALSE(fs::exists(tmp.path() / "p.pvd.partial"));
}

TEST_CASE("pvd collections give frames at one time distinct times, one double apart, so ParaView keeps each",
          "[output][pvd]") {
  TempDir tmp;
  const std::vector<double> times{0, 1e-3, 1e-3, 1e-3, 2e-3};  // three event frames at one instant
  fracviz::writePvd(tmp.path() / "p.pvd", "particles", times);
  const auto frames = readPvd(tmp.path() / "p.pvd");
  REQUIRE(frames.size() == 5);
  CHECK(frames[1].first == 1e-3);
  CHECK(frames[2].first == std::nextafter(1e-3, 1.0));
  CHECK(frames[3].first == std::nextafter(frames[2].first, 1.0));
  CHECK(frames[4].first == 2e-3);
  CHECK(frames[3].second == "particles_000003.vtp");
}

#ifdef FRACVIZ_PYTHON_VTK
TEST_CASE("scripts/paraview_open.py plans the run's spheres, contact tubes and walls from its frames", "[output][paraview]") {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  REQUIRE(runFracviz(testScene, out) == 0);
  const fs::path plan = tmp.path() / "plan.json";
  auto script = [&](const std::string& args) {
    const std::string command = quoted(FRACVIZ_PYTHON_VTK) + ' ' + quoted(sourceDir / "scripts" / "paraview_open.py") + ' ' +
                                args + " >" + quoted(plan) + " 2>&1 </dev/null";
    const int status = std::system(command.c_str());
    return status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  // The run folder (one variant, base) and the variant's folder give the same plan.
  for (const fs::path& dir : {out, out / "base"}) {
    REQUIRE(script(quoted(dir) + " --plan") == 0);
    const nlohmann::json p = nlohmann::json::parse(slurp(plan));
    CHECK(p.at("spheres").at("file") == (out / "base" / "frames" / "particles.pvd").string());
    CHECK(p.at("contacts").at("file") == (out / "base" / "frames" / "contacts.pvd").string());
    CHECK(p.at("walls").at("file") == (out / "base" / "frames" / "walls.vtp").string());
    CHECK(p.at("spheres").at("scale_array") == "radius");
    CHECK(p.at("spheres").at("opacity").get<double>() < 1);
    // A fifth of the smallest sphere (2.5 mm), read from the first frame.
    CHECK(p.at("contacts").at("tube_radius").get<double>() == Approx(0.2 * 0.0025).epsilon(1e-12));
  }
  // .vtu frames: the walls' file is the .vtu one, the radius is read from a .vtu frame.
  REQUIRE(runFracviz(testScene, tmp.path() / "vtu", "--vtk-format vtu") == 0);
  REQUIRE(script(quoted(tmp.path() / "vtu") + " --plan") == 0);
  const nlohmann::json grid = nlohmann::json::parse(slurp(plan));
  CHECK(grid.at("walls").at("file") == (tmp.path() / "vtu" / "base" / "frames" / "walls.vtu").string());
  CHECK(grid.at("contacts").at("tube_radius").get<double>() == Approx(0.2 * 0.0025).epsilon(1e-12));
  // Without ParaView, the set-up itself says what it needs; a folder without frames says so.
  CHECK(script(quoted(out)) == 1);
  CHECK_THAT(slurp(plan), Catch::Contains("needs ParaView's Python"));
  CHECK(script(quoted(tmp.path()) + " --plan") == 1);
  CHECK_THAT(slurp(plan), Catch::Contains("has no frames/ folder"));
}
#endif

TEST_CASE("a short 3D run: the VTK frames, the collections and run.h5 hold the engine's state", "[output][vtk][hdf5]") {
  TempDir tmp;
  const fs::path out = tmp.path() / "out";
  REQUIRE(runFracviz(testScene, out) == 0);
  const fs::path dir = out / "base";
  const fs::path frames = dir / "frames";

  const Reference ref = referenceRun(testScene);
  const fracviz::RunSpec& run = ref.run;
  const auto n = static_cast<Eigen::Index>(run.spheres.size());
  REQUIRE(n == 6);
  const std::size_t count = ref.frames.size();
  // 10000 steps / 50 + the start + 2 per collision (4 collisions); the final step is a frame.
  CHECK(count == 10000 / 50 + 1 + 2 * ref.log.size());
  REQUIRE(ref.log.size() >= 4);
  double gravityScale = 0;
  for (const auto& s : run.spheres) gravityScale = std::max(gravityScale, s.mass * 9.81);

  // Some frame catches a collision in progress with a non-zero force, else the checks below are weak.
  std::size_t withForce = 0, sphereSphere = 0;
  for (const Frame& f : ref.frames)
    for (const auto& [id, c] : f.active) {
      if (c.normalForce.norm() > 0) ++withForce;
      if (c.normalForce.norm() > 0 && f.contacts[0] > 0 && f.contacts[1] > 0) ++sphereSphere;
    }
  CHECK(withForce >= 4);
  CHECK(sphereSphere >= 1);

  SECTION("particles_NNNNNN.vtp and contacts_NNNNNN.vtp") {
    std::size_t files = 0;
    for (const auto& e : fs::directory_iterator(frames)) files += e.path().extension() == ".vtp";
    CHECK(files == 2 * count + 1);  // + walls.vtp
    for (std::size_t k = 0; k < count; ++k) {
      const Frame& f = ref.frames[k];
      INFO("frame " << k << " t = " << f.time);
      const auto p = readPolyData(frames / fracviz::frameFileName("particles", k));
      REQUIRE(p->GetNumberOfPoints() == n);
      REQUIRE(p->GetNumberOfVerts() == n);
      vtkPointData* pd = p->GetPointData();
      CHECK(pd->GetNumberOfArrays() == 8);
      vtkDataArray* id = arrayOf(pd, "id");
      vtkDataArray* radius = arrayOf(pd, "radius");
      vtkDataArray* mass = arrayOf(pd, "mass");
      vtkDataArray* velocity = arrayOf(pd, "velocity");
      vtkDataArray* omega = arrayOf(pd, "omega");
      vtkDataArray* force = arrayOf(pd, "force");
      vtkDataArray* torque = arrayOf(pd, "torque");
      vtkDataArray* contacts = arrayOf(pd, "active_contacts");
      CHECK(arrayOf(p->GetFieldData(), "time")->GetTuple1(0) == f.time);
      for (Eigen::Index i = 0; i < n; ++i) {
        const fracviz::Sphere& s = run.spheres[static_cast<std::size_t>(i)];
        CHECK(id->GetTuple1(i) == s.id);
        CHECK(radius->GetTuple1(i) == s.radius);
        CHECK(mass->GetTuple1(i) == s.mass);
        CHECK(close(pointOf(p, i), f.position.col(i), 1e-15));
        CHECK(close(tupleOf(velocity, i), f.velocity.col(i), 1e-15));
        CHECK(close(tupleOf(omega, i), f.omega.col(i), 1e-15));
        // World::contactForce = m (a - g) against the sum over the contacts: equal to round-off.
        CHECK(close(tupleOf(force, i), f.force.col(i), 1e-9 * gravityScale + 1e-12 * f.force.col(i).norm()));
        CHECK(close(tupleOf(torque, i), f.torque.col(i), 0));
        CHECK(tupleOf(torque, i).norm() < 1e-12);  // no friction: normal forces give no torque
        CHECK(contacts->GetTuple1(i) == f.contacts[static_cast<std::size_t>(i)]);
      }

      const auto c = readPolyData(frames / fracviz::frameFileName("contacts", k));
      REQUIRE(c->GetNumberOfLines() == static_cast<vtkIdType>(f.active.size()));
      CHECK(c->GetNumberOfPoints() == 2 * c->GetNumberOfLines());
      CHECK(arrayOf(c->GetFieldData(), "time")->GetTuple1(0) == f.time);
      vtkCellData* cd = c->GetCellData();
      vtkDataArray* normal = arrayOf(cd, "normal_force");
      vtkDataArray* tangential = arrayOf(cd, "tangential_force");
      vtkDataArray* friction = arrayOf(cd, "friction_state");
      vtkDataArray* overlap = arrayOf(cd, "overlap");
      vtkDataArray* collision = arrayOf(cd, "collision_id");
      CHECK(normal->GetNumberOfComponents() == 3);
      CHECK(tangential->GetNumberOfComponents() == 3);
      CHECK(friction->GetDataType() == VTK_INT);
      vtkNew<vtkIdList> ends;
      for (vtkIdType q = 0; q < c->GetNumberOfLines(); ++q) {
        const int cid = static_cast<int>(collision->GetTuple1(q));
        REQUIRE(f.active.count(cid) == 1);
        const ContactState& expected = f.active.at(cid);
        c->GetCellPoints(q, ends);
        REQUIRE(ends->GetNumberOfIds() == 2);
        CHECK(close(pointOf(c, ends->GetId(0)), expected.from, 1e-15));
        CHECK(close(pointOf(c, ends->GetId(1)), expected.to, 1e-15));
        CHECK(close(tupleOf(normal, q), expected.normalForce, 1e-15));
        CHECK(tupleOf(tangential, q).norm() == 0);
        CHECK(friction->GetTuple1(q) == 0);
        CHECK(overlap->GetTuple1(q) == expected.overlap);
      }
    }
  }

  SECTION("walls.vtp: one quad per wall, in its plane, framing the spheres") {
    const auto w = readPolyData(frames / "walls.vtp");
    REQUIRE(w->GetNumberOfPolys() == 6);
    CHECK(w->GetNumberOfPoints() == 24);
    vtkDataArray* ids = arrayOf(w->GetCellData(), "id");
    vtkDataArray* normals = w->GetCellData()->GetNormals();
    REQUIRE(normals != nullptr);
    vtkNew<vtkIdList> corners;
    for (vtkIdType q = 0; q < 6; ++q) {
      const fracviz::Wall& wall = run.walls[static_cast<std::size_t>(q)];
      CHECK(ids->GetTuple1(q) == wall.id);
      CHECK(close(tupleOf(normals, q), wall.normal, 1e-15));
      w->GetCellPoints(q, corners);
      REQUIRE(corners->GetNumberOfIds() == 4);
      Vec3 c[4];
      for (int k = 0; k < 4; ++k) c[k] = pointOf(w, corners->GetId(k));
      CHECK(close((c[1] - c[0]).cross(c[2] - c[1]).normalized(), wall.normal, 1e-12));
      for (const Vec3& corner : c) CHECK(std::abs(wall.distance(corner)) < 1e-15);
      // The box is 40 mm wide: each quad spans at least the box's face.
      CHECK((c[1] - c[0]).norm() >= 0.04);
      CHECK((c[3] - c[0]).norm() >= 0.04);
    }
  }

  SECTION("particles.pvd and contacts.pvd: every frame, in order, with its physical time") {
    for (const char* stem : {"particles", "contacts"}) {
      const auto listed = readPvd(frames / (std::string(stem) + ".pvd"));
      REQUIRE(listed.size() == count);
      for (std::size_t k = 0; k < count; ++k) {
        CHECK(listed[k].first == ref.frames[k].time);
        CHECK(listed[k].second == fracviz::frameFileName(stem, k));
        CHECK(fs::is_regular_file(frames / listed[k].second));
      }
    }
  }

  SECTION("run.h5: frames, particles, walls, collisions and attributes") {
    const hid_t file = H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(file >= 0);
    const auto N = static_cast<hsize_t>(count);
    const auto un = static_cast<hsize_t>(n);

    const H5Data time = readDoubles(file, "/frames/time");
    REQUIRE(time.dims == std::vector<hsize_t>{N});
    CHECK(time.maxDims[0] == H5S_UNLIMITED);
    for (std::size_t k = 0; k < count; ++k) CHECK(time.values[k] == ref.frames[k].time);

    struct Series {
      const char* path;
      Eigen::Matrix3Xd Frame::*member;
      double tolerance;
    };
    for (const Series& s : {Series{"/frames/position", &Frame::position, 0.0}, Series{"/frames/velocity", &Frame::velocity, 0.0},
                            Series{"/frames/omega", &Frame::omega, 0.0},
                            Series{"/frames/force", &Frame::force, 1e-9 * gravityScale},
                            Series{"/frames/torque", &Frame::torque, 0.0}}) {
      INFO(s.path);
      const H5Data d = readDoubles(file, s.path);
      REQUIRE(d.dims == std::vector<hsize_t>{N, un, 3});
      CHECK(d.maxDims == std::vector<hsize_t>{H5S_UNLIMITED, un, 3});
      for (std::size_t k = 0; k < count; ++k)
        for (Eigen::Index i = 0; i < n; ++i) {
          const double* row = &d.values[(k * static_cast<std::size_t>(n) + static_cast<std::size_t>(i)) * 3];
          const Eigen::Matrix3Xd& expected = ref.frames[k].*s.member;
          CHECK(close(Vec3(row[0], row[1], row[2]), expected.col(i), s.tolerance));
        }
    }

    const H5Data kt = readDoubles(file, "/frames/kinetic_energy_translational");
    const H5Data kr = readDoubles(file, "/frames/kinetic_energy_rotational");
    REQUIRE(kt.dims == std::vector<hsize_t>{N});
    REQUIRE(kr.dims == std::vector<hsize_t>{N});
    for (std::size_t k = 0; k < count; ++k) {
      double et = 0, er = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        const fracviz::Sphere& s = run.spheres[static_cast<std::size_t>(i)];
        et += 0.5 * s.mass * ref.frames[k].velocity.col(i).squaredNorm();
        er += 0.5 * s.inertia * ref.frames[k].omega.col(i).squaredNorm();
      }
      CHECK(kt.values[k] == Approx(et).epsilon(1e-14));
      CHECK(kr.values[k] == Approx(er).epsilon(1e-14));
    }
    CHECK(kr.values[0] > 0);  // sphere 2 spins

    // Chunked, compressed, extendible.
    const hid_t position = H5Dopen2(file, "/frames/position", H5P_DEFAULT);
    CHECK(readTextAttribute(position, "units") == "m");
    CHECK(readTextAttribute(position, "description") == "centre of each sphere");
    const hid_t plist = H5Dget_create_plist(position);
    CHECK(H5Pget_layout(plist) == H5D_CHUNKED);
    bool deflate = false;
    for (int f = 0; f < H5Pget_nfilters(plist); ++f) {
      unsigned flags = 0;
      size_t elements = 0;
      unsigned values[8];
      char name[64];
      unsigned config = 0;
      deflate = deflate || H5Pget_filter2(plist, static_cast<unsigned>(f), &flags, &elements, values, sizeof name, name,
                                           &config) == H5Z_FILTER_DEFLATE;
    }
    CHECK(deflate);
    H5Pclose(plist);
    H5Dclose(position);

    const std::vector<int> ids = readInts(file, "/particles/id");
    const H5Data radius = readDoubles(file, "/particles/radius");
    const H5Data mass = readDoubles(file, "/particles/mass");
    const H5Data inertia = readDoubles(file, "/particles/inertia");
    REQUIRE(ids.size() == static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < ids.size(); ++i) {
      CHECK(ids[i] == run.spheres[i].id);
      CHECK(radius.values[i] == run.spheres[i].radius);
      CHECK(mass.values[i] == run.spheres[i].mass);
      CHECK(inertia.values[i] == run.spheres[i].inertia);
    }
    CHECK(ids.back() == 7);
    const std::vector<int> wallIds = readInts(file, "/walls/id");
    const H5Data normals = readDoubles(file, "/walls/normal");
    REQUIRE(wallIds.size() == 6);
    REQUIRE(normals.dims == std::vector<hsize_t>{6, 3});
    CHECK(normals.values[3 * 1 + 2] == -1);  // wall 2, the ceiling

    // The collision log, one row per collision in order of id, the columns of collisions.csv.
    struct Row {
      int id, first, second, withWall;
      double beginTime, endTime;
      char endCriterion[32];
      char outcome[32];
      double peakForce, restitution;
    };
    const hid_t table = H5Dopen2(file, "/collisions", H5P_DEFAULT);
    REQUIRE(table >= 0);
    const hid_t fileType = H5Dget_type(table);
    CHECK(H5Tget_nmembers(fileType) == 18);
    CHECK(H5Tget_member_index(fileType, "collisional_time") == 6);
    CHECK(H5Tget_member_index(fileType, "restitution") == 17);
    // Each column with a unit says it (docs/output-format.md).
    CHECK(readTextAttribute(table, "units.t_begin") == "s");
    CHECK(readTextAttribute(table, "units.collisional_time") == "s");
    CHECK(readTextAttribute(table, "units.peak_force") == "N");
    CHECK(readTextAttribute(table, "units.min_force") == "N");
    CHECK(readTextAttribute(table, "units.peak_overlap") == "m");
    CHECK(readTextAttribute(table, "units.u_normal_end") == "m/s");
    CHECK(readTextAttribute(table, "units.restitution") == "1");
    CHECK(H5Aexists(table, "units.id") == 0);  // an id has no unit
    CHECK(readTextAttribute(table, "description.t_begin") == "begin time t_b (Def. 1)");
    CHECK(!readTextAttribute(table, "description.restitution").empty());
    const hid_t text = H5Tcopy(H5T_C_S1);
    H5Tset_size(text, 32);
    const hid_t rowType = H5Tcreate(H5T_COMPOUND, sizeof(Row));
    H5Tinsert(rowType, "id", HOFFSET(Row, id), H5T_NATIVE_INT);
    H5Tinsert(rowType, "first", HOFFSET(Row, first), H5T_NATIVE_INT);
    H5Tinsert(rowType, "second", HOFFSET(Row, second), H5T_NATIVE_INT);
    H5Tinsert(rowType, "with_wall", HOFFSET(Row, withWall), H5T_NATIVE_INT);
    H5Tinsert(rowType, "t_begin", HOFFSET(Row, beginTime), H5T_NATIVE_DOUBLE);
    H5Tinsert(rowType, "t_end", HOFFSET(Row, endTime), H5T_NATIVE_DOUBLE);
    H5Tinsert(rowType, "end_criterion", HOFFSET(Row, endCriterion), text);
    H5Tinsert(rowType, "outcome", HOFFSET(Row, outcome), text);
    H5Tinsert(rowType, "peak_force", HOFFSET(Row, peakForce), H5T_NATIVE_DOUBLE);
    H5Tinsert(rowType, "restitution", HOFFSET(Row, restitution), H5T_NATIVE_DOUBLE);
    const hid_t rowsSpace = H5Dget_space(table);
    std::vector<Row> rows(static_cast<std::size_t>(H5Sget_simple_extent_npoints(rowsSpace)));
    REQUIRE(rows.size() == ref.log.size());
    REQUIRE(H5Dread(table, rowType, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()) >= 0);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const fracviz::CollisionRecord& r = ref.log[k];
      INFO("collision " << r.id);
      CHECK(rows[k].id == r.id);
      CHECK(rows[k].first == r.first);
      CHECK(rows[k].second == r.second);
      CHECK(rows[k].withWall == (r.withWall ? 1 : 0));
      CHECK(rows[k].beginTime == r.beginTime);
      CHECK(rows[k].endTime == r.endTime);
      CHECK(std::string(rows[k].endCriterion) == std::string(fracviz::toString(r.end)));
      CHECK(std::string(rows[k].outcome) == std::string(fracviz::toString(r.outcome)));
      CHECK(rows[k].peakForce == r.peakForce);
      if (r.end == fracviz::EndCriterion::Unfinished)
        CHECK(std::isnan(rows[k].restitution));
      else
        CHECK(rows[k].restitution == r.restitution());
    }
    CHECK(std::any_of(rows.begin(), rows.end(), [](const Row& r) { return r.withWall == 0; }));
    CHECK(std::any_of(rows.begin(), rows.end(), [](const Row& r) { return r.withWall == 1; }));
    H5Sclose(rowsSpace);
    H5Tclose(rowType);
    H5Tclose(text);
    H5Tclose(fileType);
    H5Dclose(table);

    const hid_t root = H5Gopen2(file, "/", H5P_DEFAULT);
    CHECK(readAttribute<int>(root, "complete", H5T_NATIVE_INT) == 1);
    CHECK(readAttribute<double>(root, "time_reached", H5T_NATIVE_DOUBLE) == ref.frames.back().time);
    CHECK(readAttribute<int>(root, "format_version", H5T_NATIVE_INT) == 1);
    CHECK(readTextAttribute(root, "version") == FRACVIZ_VERSION);
    CHECK(readTextAttribute(root, "program") == "fracviz");
    CHECK(readTextAttribute(root, "variant") == "base");
    CHECK(readTextAttribute(root, "units").rfind("SI: m, s, kg, N", 0) == 0);
    const nlohmann::json scene = nlohmann::json::parse(readTextAttribute(root, "scene"));
    CHECK(scene == run.resolved);
    CHECK(scene == nlohmann::json::parse(slurp(dir / "scene.json")));
    CHECK(readTextAttribute(root, "scene_name") == "box3d_test");
    H5Gclose(root);
    H5Fclose(file);
  }

  SECTION("run.h5's /frames/contacts: frame by frame the contacts of contacts_NNNNNN.vtp") {
    const H5Contacts h5 = checkContactsAgainstVtp(dir);
    INFO(h5.rows.size() << " contact rows, " << h5.empty << " frames without a contact");
    CHECK(h5.empty >= 1);
    CHECK(h5.walls >= 1);
    CHECK(h5.walls < h5.rows.size());
    // The engine's contacts at each frame, and each one's pair as /collisions logs it.
    REQUIRE(h5.perFrame.size() == count);
    std::size_t offset = 0;
    for (std::size_t k = 0; k < count; ++k) {
      INFO("frame " << k);
      REQUIRE(h5.perFrame[k] == ref.frames[k].active.size());
      for (std::size_t r = offset; r < offset + h5.perFrame[k]; ++r) {
        const H5Contact& c = h5.rows[r];
        REQUIRE(ref.frames[k].active.count(c.collisionId) == 1);
        CHECK(ref.frames[k].active.at(c.collisionId).normalForce == c.normalForce);
        const fracviz::CollisionRecord& logged = ref.log.at(static_cast<std::size_t>(c.collisionId - 1));
        REQUIRE(logged.id == c.collisionId);
        CHECK(logged.first == c.first);
        CHECK(logged.second == c.second);
        CHECK(logged.withWall == c.withWall);
      }
      offset += h5.perFrame[k];
    }
  }

  SECTION("the layout documented in docs/output-format.md is the file's") {
    // Every row of the documentation's tables that names an object (`/...`) or a root attribute
    // (`@name`) exists in the file, and the file has nothing the documentation does not list.
    const std::string doc = slurp(sourceDir / "docs" / "output-format.md");
    std::set<std::string> objects, attributes;
    std::istringstream lines(doc);
    std::string line;
    while (std::getline(lines, line)) {
      if (line.rfind("| `/", 0) == 0) objects.insert(line.substr(3, line.find('`', 3) - 3));
      if (line.rfind("| `@", 0) == 0) attributes.insert(line.substr(4, line.find('`', 4) - 4));
    }
    CHECK(objects.size() >= 17);
    CHECK(attributes.size() >= 10);
    const hid_t file = H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(file >= 0);
    for (const std::string& o : objects) {
      INFO(o);
      CHECK(H5Lexists(file, o.c_str(), H5P_DEFAULT) > 0);
    }
    for (const std::string& a : attributes) {
      INFO("@" << a);
      CHECK(H5Aexists(file, a.c_str()) > 0);
    }
    std::set<std::string> present, presentAttributes;
    H5Lvisit(
        file, H5_INDEX_NAME, H5_ITER_NATIVE,
        [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
          static_cast<std::set<std::string>*>(data)->insert(std::string(1, '/').append(name));
          return 0;
        },
        &present);
    CHECK(present == objects);
    H5Aiterate2(
        file, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr,
        [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
          static_cast<std::set<std::string>*>(data)->insert(name);
          return 0;
        },
        &presentAttributes);
    CHECK(presentAttributes == attributes);
    H5Fclose(file);

    if (std::system("command -v h5dump >/dev/null 2>&1") == 0) {  // hdf5-tools (scripts/install-deps.sh)
      const fs::path dump = tmp.path() / "h5dump.txt";
      const std::string command = std::string("h5dump -H ").append(quoted(dir / "run.h5")).append(" > ").append(quoted(dump));
      REQUIRE(std::system(command.c_str()) == 0);
      const std::string header = slurp(dump);
      CHECK(header.find("DATASET \"position\"") != std::string::npos);
      const std::string dims = std::string("( ").append(std::to_string(count)).append(", 6, 3 ) / ( H5S_UNLIMITED, 6, 3 )");
      CHECK(header.find(dims) != std::string::npos);
      CHECK(header.find("ATTRIBUTE \"complete\"") != std::string::npos);
    } else {
      WARN("h5dump not installed: its check is skipped");
    }
  }
}

TEST_CASE("vtkFormat vtu: unstructured grids with the polydata's points and arrays, as vertex, line and quad cells",
          "[output][vtk][vtu]") {
  TempDir tmp;
  REQUIRE(runFracviz(testScene, tmp.path() / "vtp") == 0);
  REQUIRE(runFracviz(testScene, tmp.path() / "vtu", "--vtk-format vtu") == 0);
  const fs::path vtp = tmp.path() / "vtp" / "base" / "frames", vtu = tmp.path() / "vtu" / "base" / "frames";

  std::size_t vtpFiles = 0, vtuFiles = 0;
  for (const auto& e : fs::directory_iterator(vtu)) {
    vtuFiles += e.path().extension() == ".vtu";
    vtpFiles += e.path().extension() == ".vtp";
  }
  CHECK(vtpFiles == 0);
  const auto listed = readPvd(vtu / "particles.pvd");
  const std::size_t count = listed.size();
  CHECK(count == readPvd(vtp / "particles.pvd").size());
  CHECK(vtuFiles == 2 * count + 1);  // + walls.vtu
  REQUIRE(count > 200);

  std::size_t withContacts = 0;
  for (std::size_t k = 0; k < count; ++k) {
    INFO("frame " << k);
    CHECK(listed[k].second == fracviz::frameFileName("particles", k, ".vtu"));
    const auto p = readPolyData(vtp / fracviz::frameFileName("particles", k));
    const auto pu = readUnstructuredGrid(vtu / fracviz::frameFileName("particles", k, ".vtu"));
    REQUIRE(pu->GetNumberOfPoints() == p->GetNumberOfPoints());
    REQUIRE(pu->GetNumberOfCells() == p->GetNumberOfPoints());
    for (vtkIdType i = 0; i < p->GetNumberOfPoints(); ++i) checkSameCell(p, pu, i, VTK_VERTEX);
    checkSameArrays(p->GetPointData(), pu->GetPointData());
    checkSameArrays(p->GetFieldData(), pu->GetFieldData());

    const auto c = readPolyData(vtp / fracviz::frameFileName("contacts", k));
    const auto cu = readUnstructuredGrid(vtu / fracviz::frameFileName("contacts", k, ".vtu"));
    REQUIRE(cu->GetNumberOfCells() == c->GetNumberOfLines());
    for (vtkIdType q = 0; q < c->GetNumberOfLines(); ++q) checkSameCell(c, cu, q, VTK_LINE);
    checkSameArrays(c->GetCellData(), cu->GetCellData());
    checkSameArrays(c->GetFieldData(), cu->GetFieldData());
    withContacts += c->GetNumberOfLines() > 0;
  }
  CHECK(withContacts >= 4);

  const auto w = readPolyData(vtp / "walls.vtp");
  const auto wu = readUnstructuredGrid(vtu / "walls.vtu");
  REQUIRE(wu->GetNumberOfCells() == 6);
  for (vtkIdType q = 0; q < 6; ++q) checkSameCell(w, wu, q, VTK_QUAD);
  checkSameArrays(w->GetCellData(), wu->GetCellData());
  REQUIRE(wu->GetCellData()->GetNormals() != nullptr);
}

namespace {

// The rows of a figure's CSV (panel, x_title, y_title, series, x, y) of one series, as (x, y).
std::vector<std::pair<double, double>> seriesOf(const fs::path& csv, const std::string& series) {
  std::ifstream in(csv);
  std::string row;
  std::getline(in, row);
  REQUIRE(row == "panel,x_title,y_title,series,x,y");
  std::vector<std::pair<double, double>> points;
  while (std::getline(in, row)) {
    const auto cells = fracviz_test::csvCells(row);
    REQUIRE(cells.size() == 6);
    if (cells[3] == series) points.emplace_back(std::stod(cells[4]), std::stod(cells[5]));
  }
  INFO(csv.string() << ", series " << series);
  REQUIRE(!points.empty());
  return points;
}

}  // namespace

TEST_CASE("the standard plots: energies as in the VTK frames, collisions in progress and begun as in collisions.csv",
          "[output][figures]") {
  TempDir tmp;
  nlohmann::json scene = nlohmann::json::parse(slurp(testScene));
  scene["figures"] = {{{"name", "energy"}, {"variants", {"base"}}},
                      {{"name", "contacts"}, {"variants", {"base"}}},
                      {{"name", "collision_rate"}, {"variants", {"base"}}}};
  const fs::path scenePath = tmp.path() / "box3d_plots.json";
  std::ofstream(scenePath) << scene.dump(2);
  const fs::path out = tmp.path() / "out";
  REQUIRE(runFracviz(scenePath, out) == 0);
  const fs::path figures = out / "figures", frames = out / "base" / "frames";
  for (const char* name : {"energy", "contacts", "collision_rate"}) {
    CHECK(fs::is_regular_file(figures / (std::string(name) + ".png")));
    CHECK(fs::is_regular_file(figures / (std::string(name) + ".csv")));
  }

  // Energy: each frame's 1/2 m v^2 + 1/2 (2/5 m r^2) w^2 and m g z, from the .vtp (another file,
  // another writer), against the figure's numbers.
  const auto total = seriesOf(figures / "energy.csv", "base total");
  const auto rotational = seriesOf(figures / "energy.csv", "base rotational");
  const auto change = seriesOf(figures / "energy.csv", "base");
  const auto listed = readPvd(frames / "particles.pvd");
  REQUIRE(total.size() == listed.size());
  REQUIRE(change.size() == listed.size());
  const Vec3 g(scene["gravity"][0].get<double>(), scene["gravity"][1].get<double>(), scene["gravity"][2].get<double>());
  REQUIRE(g.norm() > 0);
  double start = 0, largest = 0;
  for (std::size_t k = 0; k < listed.size(); ++k) {
    INFO("frame " << k);
    const auto p = readPolyData(frames / fracviz::frameFileName("particles", k));
    vtkDataArray* mass = arrayOf(p->GetPointData(), "mass");
    vtkDataArray* radius = arrayOf(p->GetPointData(), "radius");
    vtkDataArray* velocity = arrayOf(p->GetPointData(), "velocity");
    vtkDataArray* omega = arrayOf(p->GetPointData(), "omega");
    double kinetic = 0, spin = 0, height = 0;
    for (vtkIdType i = 0; i < p->GetNumberOfPoints(); ++i) {
      const double m = mass->GetTuple1(i), r = radius->GetTuple1(i);
      kinetic += 0.5 * m * tupleOf(velocity, i).squaredNorm();
      spin += 0.5 * 0.4 * m * r * r * tupleOf(omega, i).squaredNorm();
      height -= m * g.dot(pointOf(p, i));
    }
    const double energy = kinetic + spin + height;
    if (k == 0) start = energy;
    largest = std::max(largest, kinetic + spin);
    CHECK(total[k].first == arrayOf(p->GetFieldData(), "time")->GetTuple1(0));
    CHECK(total[k].second == Approx(kinetic + spin).epsilon(1e-12));
    CHECK(rotational[k].second == Approx(spin).margin(1e-12 * largest));
    CHECK(change[k].second == Approx(energy - start).margin(1e-9 * largest));
  }
  CHECK(change.front().second == 0);
  CHECK(change.back().second < -0.1 * largest);  // the fractional law dissipates: energy is lost

  // Collisions in progress just after every change of the count and at the end, recounted from
  // collisions.csv; and the collisions begun in each of the 50 bins.
  std::vector<std::array<double, 4>> rows;  // t_begin, t_end (the duration if unfinished), with_wall, finished
  {
    std::ifstream in(out / "base" / "collisions.csv");
    std::string line;
    std::getline(in, line);
    const auto header = fracviz_test::csvCells(line);
    const auto column = [&](const char* name) {
      return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
    };
    const std::size_t b = column("t_begin"), e = column("t_end"), w = column("with_wall");
    REQUIRE(w < header.size());
    while (std::getline(in, line)) {
      const auto cells = fracviz_test::csvCells(line);
      const double end = cells[e] == "nan" ? scene["time"]["duration"].get<double>() : std::stod(cells[e]);
      rows.push_back({std::stod(cells[b]), end, std::stod(cells[w]), cells[e] == "nan" ? 0.0 : 1.0});
    }
  }
  REQUIRE(rows.size() >= 4);
  for (const bool walls : {false, true}) {
    const auto steps = seriesOf(figures / "contacts.csv", walls ? "base with walls" : "base");
    std::size_t changes = 0;
    for (std::size_t k = 1; k < steps.size(); ++k) {
      if (steps[k].first != steps[k - 1].first) continue;  // a step: the count after it at steps[k]
      ++changes;
      const double t = steps[k].first;
      int count = 0;
      for (const auto& r : rows) count += (!walls || r[2] != 0) && r[0] <= t && t < r[1];
      INFO("t = " << t << (walls ? " (walls)" : ""));
      CHECK(steps[k].second == count);
      CHECK(steps[k - 1].second != steps[k].second);
    }
    CHECK(changes >= (walls ? 2 : rows.size()));
  }
  const auto rate = seriesOf(figures / "collision_rate.csv", "base begun");
  const auto endRate = seriesOf(figures / "collision_rate.csv", "base ended");
  REQUIRE(rate.size() == 2 * fracviz::render::collisionRateBins);
  REQUIRE(endRate.size() == 2 * fracviz::render::collisionRateBins);
  const double width = scene["time"]["duration"].get<double>() / fracviz::render::collisionRateBins;
  double begun = 0;
  for (std::size_t bin = 0; bin < fracviz::render::collisionRateBins; ++bin) {
    const double from = static_cast<double>(bin) * width, to = static_cast<double>(bin + 1) * width;
    std::size_t count = 0, finished = 0;
    for (const auto& r : rows) {
      count += r[0] >= from && r[0] < to;
      finished += r[3] != 0 && r[1] >= from && (r[1] < to || bin + 1 == fracviz::render::collisionRateBins);
    }
    CHECK(rate[2 * bin].first == Approx(from).margin(1e-15));
    CHECK(rate[2 * bin].second * width == Approx(static_cast<double>(count)).margin(1e-9));
    CHECK(endRate[2 * bin].second * width == Approx(static_cast<double>(finished)).margin(1e-9));
    begun += rate[2 * bin].second * width;
  }
  CHECK(begun == Approx(static_cast<double>(rows.size())).margin(1e-9));
}

TEST_CASE("run.h5's contacts with several at once: friction, and the packing engine's unnumbered collisions",
          "[output][vtk][hdf5]") {
  TempDir tmp;
  SECTION("five_particle a=0.01: sphere 1 on the four others, with friction") {
    REQUIRE(runFracviz(sourceDir / "scenes" / "five_particle.json", tmp.path() / "out", " --no-figures --variant a=0.01") == 0);
    const H5Contacts h5 = checkContactsAgainstVtp(tmp.path() / "out" / "a=0.01");
    INFO(h5.rows.size() << " contact rows, " << h5.empty << " frames without a contact, " << h5.several << " with two or more");
    CHECK(h5.empty >= 1);
    CHECK(h5.several >= 1);
    CHECK(h5.walls == 0);
    CHECK(std::all_of(h5.rows.begin(), h5.rows.end(), [](const H5Contact& c) { return c.collisionId > 0; }));
    // Friction acts: a tangential force in the tangent plane (normal to the normal force) and a friction state.
    std::size_t sticking = 0;
    for (const H5Contact& c : h5.rows)
      if (c.tangentialForce.norm() > 0 && c.normalForce.norm() > 0) {
        ++sticking;
        CHECK(std::abs(c.tangentialForce.dot(c.normalForce.normalized())) <= 1e-9 * c.tangentialForce.norm());
        CHECK(c.frictionState > 0);
      }
    CHECK(sticking >= 1);
  }
  SECTION("packing_box: many contacts, walls among them, collision id 0 until a collision ends") {
    REQUIRE(runFracviz(sourceDir / "tests" / "scenes" / "packing_box.json", tmp.path() / "out", " --no-figures") == 0);
    const H5Contacts h5 = checkContactsAgainstVtp(tmp.path() / "out" / "base");
    INFO(h5.rows.size() << " contact rows, " << h5.empty << " frames without a contact, " << h5.several << " with two or more");
    CHECK(h5.empty >= 1);
    CHECK(h5.several >= 1);
    CHECK(h5.walls >= 1);
    CHECK(std::all_of(h5.rows.begin(), h5.rows.end(), [](const H5Contact& c) { return c.collisionId == 0; }));
  }
}

TEST_CASE("output.vtk and output.hdf5 switch the 3D outputs off, the CSV files stay", "[output]") {
  TempDir tmp;
  nlohmann::json scene = nlohmann::json::parse(slurp(testScene));
  scene["time"]["duration"] = 1e-3;
  scene["output"]["vtk"] = false;
  scene["output"]["hdf5"] = false;
  std::ofstream(tmp.path() / "scene.json") << scene.dump();
  const fs::path out = tmp.path() / "out";
  REQUIRE(runFracviz(tmp.path() / "scene.json", out) == 0);
  CHECK_FALSE(fs::exists(out / "base" / "frames"));
  CHECK_FALSE(fs::exists(out / "base" / "run.h5"));
  CHECK(fs::is_regular_file(out / "base" / "timeseries.csv"));
  CHECK(fs::is_regular_file(out / "base" / "collisions.csv"));
}

TEST_CASE("a run whose state becomes non-finite stops naming the particle, collision and time, and its files stay valid and say incomplete",
          "[output][failure]") {
  TempDir tmp;
  const fs::path out = tmp.path() / "out", err = tmp.path() / "stderr.txt";
  const std::string command = quoted(FRACVIZ_EXE) + ' ' + quoted(sourceDir / "tests" / "scenes" / "blow_up.json") +
                              " -q -o " + quoted(out) + " >/dev/null 2>" + quoted(err) + " </dev/null";
  const int status = std::system(command.c_str());
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);
  const std::string message = slurp(err);
  INFO("stderr: " << message);
  // k = 1e300 N/m: the first step in collision overflows.
  // The time-step check's trial collision fails first, and says so (a warning); then the run.
  CHECK(message.rfind("fracviz: warning: variant base: a trial head-on collision at a twentieth of time.step failed (", 0) == 0);
  CHECK(message.find("\nfracviz: variant base failed at t = ") != std::string::npos);
  CHECK(message.find("the state became non-finite between t = ") != std::string::npos);
  CHECK(message.find(": particle 1 (") != std::string::npos);
  CHECK(message.find("in collision 1 (1-7, begun at t = ") != std::string::npos);

  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  CHECK(summary["complete"] == false);
  REQUIRE(summary["variants"].size() == 1);
  CHECK(summary["variants"][0]["complete"] == false);
  CHECK(summary["variants"][0]["error"].get<std::string>().find("particle 1 (") != std::string::npos);
  const double reached = summary["variants"][0]["time_reached"].get<double>();
  CHECK(reached > 0);
  CHECK(reached < 1e-5);

  // No .partial file is left; run.h5 and the collections are complete files marked incomplete.
  for (const auto& entry : fs::recursive_directory_iterator(out))
    CHECK(entry.path().extension() != ".partial");
  CHECK_FALSE(fs::exists(out / "base" / "timeseries.csv"));
  const hid_t file = H5Fopen((out / "base" / "run.h5").string().c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(file >= 0);
  const hid_t root = H5Gopen2(file, "/", H5P_DEFAULT);
  CHECK(readAttribute<int>(root, "complete", H5T_NATIVE_INT) == 0);
  CHECK(readAttribute<double>(root, "time_reached", H5T_NATIVE_DOUBLE) == reached);
  H5Gclose(root);
  H5Fclose(file);
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName((out / "base" / "frames" / "particles_000000.vtp").string().c_str());
  reader->Update();
  CHECK(reader->GetOutput()->GetNumberOfPoints() == 2);
  CHECK(fs::is_regular_file(out / "base" / "frames" / "particles.pvd"));
}
