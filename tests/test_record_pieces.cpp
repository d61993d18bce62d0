// run.h5 across checkpoints (results/Hdf5RunWriter.hpp): HDF5 does not keep a file readable when
// a process dies while writing it, so a checkpoint closes the file being written and the frames
// after it go to a new piece. These tests drive the writer by hand on tests/scenes/box3d.json, its
// spheres 1 and 2 and sphere 3 and the floor set a few steps from contact (so that the contacts
// of /frames/contacts begin, overlap and go on across the checkpoints):
// nothing a checkpoint needs is written after it, a restart from the files a SIGKILL leaves (the
// piece being written turned to garbage) ends with the same datasets as the uninterrupted record,
// and so does a restart from a stopped run's run.h5; and on 3375 spheres in free flight, whose
// frames the merge copies as compressed chunks.
#include "engine/core/StateArchive.hpp"
#include "results/Hdf5RunWriter.hpp"
#include "results/ParticleLoads.hpp"
#include "scene/SceneLoader.hpp"
#include "scene/WorldBuilder.hpp"
#include "TempDir.hpp"

#include <catch2/catch.hpp>
#include <hdf5.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const fs::path sourceDir = FRACVIZ_SOURCE_DIR;

fracviz::RunSpec boxRun() {
  fracviz::RunSpec run = fracviz::loadScene(sourceDir / "tests" / "scenes" / "box3d.json").runs.at(0);
  run.flushEvery = 1;  // every frame reaches the file at once, as a long run's would between two checkpoints
  // Sphere 1 20 um from sphere 2 (closing at 0.6 m/s), sphere 3 10 um above the floor (at 0.2 m/s).
  const fracviz::Vec3 offset = run.initial.position.col(1) - run.initial.position.col(0);
  const double contactDistance = run.spheres[0].radius + run.spheres[1].radius + 20e-6;
  run.initial.position.col(0) = run.initial.position.col(1) - offset.normalized() * contactDistance;
  run.initial.position(2, 2) = run.spheres[2].radius + 10e-6;
  return run;
}

// The world of `run`, stepped `steps` times.
std::unique_ptr<fracviz::Simulation> worldAfter(const fracviz::RunSpec& run, int steps) {
  auto world = fracviz::buildSimulation(run);
  for (int k = 0; k < steps; ++k) world->step();
  return world;
}

// box3d's laws and step for n^3 spheres in free flight, no walls: a frame of the per-sphere series
// (n^3 x 3 doubles) is larger than the 64 KB that make the writer chunk one frame at a time.
fracviz::RunSpec latticeRun(int n) {
  fracviz::RunSpec run = boxRun();
  run.walls.clear();
  run.trace.clear();
  run.localFrames.clear();
  run.spheres.clear();
  const auto count = static_cast<Eigen::Index>(n * n * n);
  run.initial.position.setZero(3, count);
  run.initial.velocity.setZero(3, count);
  run.initial.omega.setZero(3, count);
  for (Eigen::Index k = 0; k < count; ++k) {
    run.spheres.push_back(fracviz::Sphere::solid(static_cast<int>(k) + 1, 1e-3, 1e-5));
    const auto cell = [](Eigen::Index i) { return static_cast<double>(i); };
    run.initial.position.col(k) = fracviz::Vec3(cell(k % n), cell((k / n) % n), cell(k / (n * n))) * 3e-3;
    run.initial.velocity.col(k) = fracviz::Vec3(0.01 * cell(k % 7), -0.02 * cell(k % 5), 0.03);
  }
  return run;
}

// One frame per step for `steps` steps.
void writeSteps(fracviz::Hdf5RunWriter& writer, fracviz::Simulation& world, int steps) {
  fracviz::ParticleLoads loads;
  for (int k = 0; k < steps; ++k) {
    world.step();
    const std::vector<fracviz::ContactView> contacts = world.contacts();
    loads.update(world, contacts);
    writer.writeFrame(world, loads, contacts);
  }
}

void writeStart(fracviz::Hdf5RunWriter& writer, const fracviz::Simulation& world) {
  fracviz::ParticleLoads loads;
  const std::vector<fracviz::ContactView> contacts = world.contacts();
  loads.update(world, contacts);
  writer.writeFrame(world, loads, contacts);
}

std::string bytesOf(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::map<std::string, std::string> filesIn(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files[e.path().filename().string()] = bytesOf(e.path());
  return files;
}

std::vector<std::string> namesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

struct Series {
  std::vector<hsize_t> dims;
  std::vector<double> values;
};

Series readSeries(const fs::path& file, const char* name) {
  Series s;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t d = H5Dopen2(f, (std::string("frames/") + name).c_str(), H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t space = H5Dget_space(d);
  s.dims.resize(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, s.dims.data(), nullptr);
  s.values.resize(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  if (!s.values.empty()) CHECK(H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.values.data()) >= 0);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return s;
}

int completeOf(const fs::path& file) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  int complete = -1;
  const hid_t a = H5Aopen(f, "complete", H5P_DEFAULT);
  REQUIRE(a >= 0);
  H5Aread(a, H5T_NATIVE_INT, &complete);
  H5Aclose(a);
  H5Fclose(f);
  return complete;
}

hsize_t collisionRows(const fs::path& file) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t d = H5Dopen2(f, "collisions", H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t space = H5Dget_space(d);
  hsize_t rows = 0;
  H5Sget_simple_extent_dims(space, &rows, nullptr);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  return rows;
}

// Every frame series and contact series of two records, value for value.
void checkSameFrames(const fs::path& a, const fs::path& b, hsize_t frames) {
  for (const char* name : {"time", "position", "velocity", "omega", "force", "torque", "kinetic_energy_translational",
                           "kinetic_energy_rotational", "contact_count"}) {
    INFO("/frames/" << name);
    const Series x = readSeries(a, name), y = readSeries(b, name);
    CHECK(x.dims.at(0) == frames);
    CHECK(x.dims == y.dims);
    CHECK(x.values == y.values);
  }
  double contacts = 0;
  for (double c : readSeries(a, "contact_count").values) contacts += c;
  for (const char* name : {"contacts/first", "contacts/second", "contacts/with_wall", "contacts/point", "contacts/normal_force",
                           "contacts/tangential_force", "contacts/overlap", "contacts/friction_state",
                           "contacts/collision_id"}) {
    INFO("/frames/" << name);
    const Series x = readSeries(a, name), y = readSeries(b, name);
    CHECK(x.dims.at(0) == static_cast<hsize_t>(contacts));
    CHECK(x.dims == y.dims);
    CHECK(x.values == y.values);
  }
}

// The frames with no contact and with two or more (each > 0 for the checks above to mean something).
std::pair<int, int> framesWithoutAndWithSeveral(const fs::path& file) {
  const Series counts = readSeries(file, "contact_count");
  return {static_cast<int>(std::count(counts.values.begin(), counts.values.end(), 0.0)),
          static_cast<int>(std::count_if(counts.values.begin(), counts.values.end(), [](double c) { return c >= 2; }))};
}

// The uninterrupted record of 1 + `steps` frames.
void wholeRecord(const fs::path& dir, const fracviz::RunSpec& run, int steps) {
  fs::create_directories(dir);
  auto world = fracviz::buildSimulation(run);
  fracviz::Hdf5RunWriter writer(dir / "run.h5", run, *world, "test", run.resolved.dump());
  writeStart(writer, *world);
  writeSteps(writer, *world, steps);
  world->finish();
  writer.close(*world, true);
}

}  // namespace

TEST_CASE("run.h5: a checkpoint closes the file being written, and what it needs is never written again") {
  TempDir tmp;
  const fracviz::RunSpec run = boxRun();
  const fs::path whole = tmp.path() / "whole", dir = tmp.path() / "run", killed = tmp.path() / "killed";
  wholeRecord(whole, run, 80);
  const auto [withoutContact, severalContacts] = framesWithoutAndWithSeveral(whole / "run.h5");
  const std::vector<double> counts = readSeries(whole / "run.h5", "contact_count").values;
  INFO(withoutContact << " frames without a contact, " << severalContacts << " with two or more; at the checkpoints "
                      << counts.at(19) << " and " << counts.at(49) << "; collisions ended " << collisionRows(whole / "run.h5"));
  CHECK(withoutContact >= 1);
  CHECK(severalContacts >= 1);

  fs::create_directories(dir);
  auto world = fracviz::buildSimulation(run);
  auto writer = std::make_unique<fracviz::Hdf5RunWriter>(dir / "run.h5", run, *world, "test", run.resolved.dump());
  writeStart(*writer, *world);
  writeSteps(*writer, *world, 19);
  fracviz::StateWriter first;
  writer->save(first);  // 20 frames
  CHECK(namesIn(dir) == std::vector<std::string>{"run.h5.20.partial", "run.h5.partial"});
  const auto atFirst = filesIn(dir);
  writeSteps(*writer, *world, 30);
  fracviz::StateWriter second;
  writer->save(second);  // 50 frames
  CHECK(namesIn(dir) == std::vector<std::string>{"run.h5.20.partial", "run.h5.50.partial", "run.h5.partial"});
  writeSteps(*writer, *world, 10);  // flushed: in the files when the copy below is made
  CHECK(bytesOf(dir / "run.h5.partial") == atFirst.at("run.h5.partial"));
  const auto atSecond = filesIn(dir);

  // What a SIGKILL now leaves: the files as they are, the piece being written in any state.
  fs::copy(dir, killed);
  std::ofstream(killed / "run.h5.50.partial", std::ios::binary | std::ios::trunc) << std::string(3000, '\x5a');
  std::ofstream(killed / "run.h5.merged.partial") << "left by a merge that was killed";

  writeSteps(*writer, *world, 21);
  world->finish();
  writer->close(*world, true);
  writer.reset();
  CHECK(namesIn(dir) == std::vector<std::string>{"run.h5"});
  checkSameFrames(dir / "run.h5", whole / "run.h5", 81);
  CHECK(completeOf(dir / "run.h5") == 1);

  SECTION("the restart continues from the checkpoint's pieces") {
    fracviz::StateReader resume(second.bytes());
    auto again = worldAfter(run, 49);
    fracviz::Hdf5RunWriter restarted(killed / "run.h5", run, resume);
    resume.expectEnd();
    CHECK(namesIn(killed) == std::vector<std::string>{"run.h5.20.partial", "run.h5.50.partial", "run.h5.partial"});
    CHECK(bytesOf(killed / "run.h5.partial") == atSecond.at("run.h5.partial"));  // read, not written
    CHECK(bytesOf(killed / "run.h5.20.partial") == atSecond.at("run.h5.20.partial"));
    CHECK(restarted.frames() == 50);
    writeSteps(restarted, *again, 31);
    again->finish();
    restarted.close(*again, true);
    CHECK(namesIn(killed) == std::vector<std::string>{"run.h5"});
    checkSameFrames(killed / "run.h5", whole / "run.h5", 81);
    CHECK(completeOf(killed / "run.h5") == 1);
  }
  SECTION("the restart from the first checkpoint drops the pieces written after it") {
    fracviz::StateReader resume(first.bytes());
    auto again = worldAfter(run, 19);
    fracviz::Hdf5RunWriter restarted(killed / "run.h5", run, resume);
    CHECK(namesIn(killed) == std::vector<std::string>{"run.h5.20.partial", "run.h5.partial"});
    writeSteps(restarted, *again, 61);
    again->finish();
    restarted.close(*again, true);
    checkSameFrames(killed / "run.h5", whole / "run.h5", 81);
  }
  SECTION("a piece the checkpoint needs that is gone is named") {
    fs::remove(killed / "run.h5.20.partial");
    fracviz::StateReader resume(second.bytes());
    CHECK_THROWS_WITH(fracviz::Hdf5RunWriter(killed / "run.h5", run, resume),
                      Catch::Contains("run.h5.partial: /frames/time has 20 frames, fewer than the 50 the checkpoint needs from it"));
  }
}

TEST_CASE("run.h5: a stopped run's record is whole, and a restart from it, killed and restarted again, ends the same") {
  TempDir tmp;
  const fracviz::RunSpec run = boxRun();
  const fs::path whole = tmp.path() / "whole", dir = tmp.path() / "run";
  wholeRecord(whole, run, 60);

  fs::create_directories(dir);
  fracviz::StateWriter atStop;
  {  // stopped after 20 frames: the checkpoint, then the final frame, then the files closed
    auto world = fracviz::buildSimulation(run);
    fracviz::Hdf5RunWriter writer(dir / "run.h5", run, *world, "test", run.resolved.dump());
    writeStart(writer, *world);
    writeSteps(writer, *world, 19);
    writer.save(atStop);
    writeSteps(writer, *world, 1);
    world->finish();
    writer.close(*world, false);
  }
  CHECK(namesIn(dir) == std::vector<std::string>{"run.h5"});
  CHECK(completeOf(dir / "run.h5") == 0);
  CHECK(readSeries(dir / "run.h5", "time").dims.at(0) == 21);  // the last state is a frame
  const std::string stoppedBytes = bytesOf(dir / "run.h5");

  fracviz::StateWriter later;
  {  // restarted, checkpointed after 40 frames, killed 5 frames later
    fracviz::StateReader resume(atStop.bytes());
    auto world = worldAfter(run, 19);
    fracviz::Hdf5RunWriter writer(dir / "run.h5", run, resume);
    CHECK(namesIn(dir) == std::vector<std::string>{"run.h5.20.partial", "run.h5.partial"});
    writeSteps(writer, *world, 20);
    writer.save(later);
    writeSteps(writer, *world, 5);
    fs::copy(dir, tmp.path() / "killed");
  }
  const fs::path killed = tmp.path() / "killed";
  CHECK(bytesOf(killed / "run.h5.partial") == stoppedBytes);  // the stopped run's run.h5, renamed and not written
  std::ofstream(killed / "run.h5.40.partial", std::ios::binary | std::ios::trunc) << "garbage";

  fracviz::StateReader resume(later.bytes());
  auto world = worldAfter(run, 39);
  fracviz::Hdf5RunWriter writer(killed / "run.h5", run, resume);
  writeSteps(writer, *world, 21);
  world->finish();
  writer.close(*world, true);
  CHECK(namesIn(killed) == std::vector<std::string>{"run.h5"});
  checkSameFrames(killed / "run.h5", whole / "run.h5", 61);
  CHECK(completeOf(killed / "run.h5") == 1);
}

TEST_CASE("run.h5: frames larger than a chunk are copied from the pieces still compressed, with the same values") {
  TempDir tmp;
  const fracviz::RunSpec run = latticeRun(15);  // 3375 spheres: 81 KB per frame of a per-sphere series
  const fs::path whole = tmp.path() / "whole", dir = tmp.path() / "run";
  wholeRecord(whole, run, 12);
  fs::create_directories(dir);
  auto world = fracviz::buildSimulation(run);
  fracviz::Hdf5RunWriter writer(dir / "run.h5", run, *world, "test", run.resolved.dump());
  writeStart(writer, *world);
  for (int piece = 0; piece < 3; ++piece) {
    writeSteps(writer, *world, 4);
    fracviz::StateWriter checkpoint;
    writer.save(checkpoint);
  }
  world->finish();
  writer.close(*world, true);
  CHECK(namesIn(dir) == std::vector<std::string>{"run.h5"});
  checkSameFrames(dir / "run.h5", whole / "run.h5", 13);
  const Series position = readSeries(dir / "run.h5", "position");
  REQUIRE(position.dims == std::vector<hsize_t>{13, 3375, 3});
  CHECK(position.values[(12 * 3375 + 3374) * 3 + 2] == Approx(14 * 3e-3 + 12 * run.settings.timeStep * 0.03));
}
