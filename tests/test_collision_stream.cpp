// The collision log streamed (engine/contact/CollisionSink.hpp, results/CollisionStream.hpp): the engines
// hand each record on in order of id and keep no log, the streamed collisions.csv is the file the
// log held in memory gives, and a checkpoint in the middle of collisions continues to the same
// records and files.
#include "RunFracviz.hpp"
#include "ThrownBox.hpp"
#include "TempDir.hpp"
#include "engine/laws/fractional/FractionalLaw.hpp"
#include "engine/packing/PackingWorld.hpp"
#include "engine/core/StateArchive.hpp"
#include "engine/world/World.hpp"
#include "results/CollisionLogWriter.hpp"
#include "results/CollisionStream.hpp"
#include "scene/SceneLoader.hpp"
#include "scene/WorldBuilder.hpp"

#include <catch2/catch.hpp>
#include <hdf5.h>

#include <algorithm>
#include <random>

namespace fs = std::filesystem;
using namespace fracviz;

namespace {

const fs::path sourceDir = FRACVIZ_SOURCE_DIR;

// What a sink was handed, and whether it came in order of id.
struct Recorder final : CollisionSink {
  std::vector<CollisionRecord> records;
  int outOfOrder = 0;
  void ended(const CollisionRecord& r) override {
    if (r.id != static_cast<int>(records.size()) + 1) ++outOfOrder;
    records.push_back(r);
  }
};

// collisions.csv's rows of `records`: equal rows are equal records to the file's precision (the
// shortest round trip: every bit of every number written).
std::vector<std::string> rowsOf(const std::vector<CollisionRecord>& records) {
  std::vector<std::string> rows;
  for (const CollisionRecord& r : records) {
    rows.emplace_back();
    appendCollisionRow(rows.back(), r);
  }
  return rows;
}

std::vector<CollisionRecord> recordsOf(const CollisionLog& log) { return {log.begin(), log.end()}; }

// The thrown box without spin: sphere-wall collisions lasting longer than pairs end out of id order.
std::unique_ptr<World> thrownBox() {
  return testing::thrownBox(std::make_shared<FractionalLaw>(5000, 0.1, 0.3), false);
}

constexpr double boxTime = 0.02;

}  // namespace

TEST_CASE("World streams its records in order of id although they end out of order, and keeps only the few that wait") {
  auto memory = thrownBox();
  memory->advanceTo(boxTime);
  const CollisionLog& ended = memory->log();
  REQUIRE(ended.size() > 100);
  REQUIRE_FALSE(std::is_sorted(ended.begin(), ended.end(),
                               [](const CollisionRecord& a, const CollisionRecord& b) { return a.id < b.id; }));
  const std::size_t going = memory->active().size();
  memory->finish();

  auto streamed = thrownBox();
  Recorder sink;
  streamed->streamCollisions(&sink);
  std::size_t mostHeld = 0, heldSteps = 0;
  while (streamed->time() < boxTime - 1e-9 * 2e-6) {
    streamed->step();
    mostHeld = std::max(mostHeld, streamed->log().size());
    if (!streamed->log().empty()) ++heldSteps;
  }
  const std::size_t released = sink.records.size();
  streamed->finish();
  WARN("thrown box: " << memory->log().size() << " collisions (" << going << " unfinished), at most " << mostHeld
                      << " held back at once, " << released << " released before finish()");
  CHECK(heldSteps > 0);   // some did wait for a lower id
  CHECK(mostHeld < 40);   // a few, not the log: the collisions that overlap in time
  CHECK(released + mostHeld >= ended.size());
  CHECK(streamed->log().empty());
  CHECK(sink.outOfOrder == 0);
  CHECK(rowsOf(sink.records) == rowsOf(recordsOf(memory->log())));
}

TEST_CASE("a World saved while records wait for a lower id continues to the same streamed records") {
  auto whole = thrownBox();
  Recorder all;
  whole->streamCollisions(&all);
  whole->advanceTo(boxTime);
  whole->finish();
  REQUIRE(all.records.size() > 100);

  auto first = thrownBox();
  Recorder before;
  first->streamCollisions(&before);
  // Save at the first step after 5 ms where records are held back, so the checkpoint carries them.
  while (first->time() < 0.005 || first->log().empty()) first->step();
  const std::size_t held = first->log().size();
  StateWriter out;
  first->save(out);

  auto second = thrownBox();
  StateReader in(out.bytes());
  second->restore(in);
  Recorder after;
  second->streamCollisions(&after);
  second->advanceTo(boxTime);
  second->finish();

  INFO("saved at t = " << first->time() << " s with " << held << " records held and " << first->active().size()
                       << " collisions going");
  CHECK(held > 0);
  CHECK(first->active().size() > 0);
  std::vector<CollisionRecord> joined = before.records;
  joined.insert(joined.end(), after.records.begin(), after.records.end());
  CHECK(before.outOfOrder == 0);
  CHECK(rowsOf(joined) == rowsOf(all.records));
}

TEST_CASE("PackingWorld with a sink keeps no log however many collisions end, and streams the records it would have kept") {
  const RunSpec run = loadScene(sourceDir / "tests" / "scenes" / "packing_box.json").runs.front();
  auto memory = buildSimulation(run, 1);
  while (memory->time() < run.duration - 1e-9 * run.settings.timeStep) memory->step();
  memory->finish();
  REQUIRE(memory->log().size() > 50);

  auto streamed = buildSimulation(run, 2);
  Recorder sink;
  streamed->streamCollisions(&sink);
  std::size_t mostKept = 0;
  while (streamed->time() < run.duration - 1e-9 * run.settings.timeStep) {
    streamed->step();
    mostKept = std::max(mostKept, streamed->log().size());
  }
  streamed->finish();
  CHECK(mostKept == 0);
  CHECK(streamed->log().empty());
  CHECK(sink.outOfOrder == 0);
  CHECK(sink.records.size() == memory->log().size());
  CHECK(rowsOf(sink.records) == rowsOf(recordsOf(memory->log())));
}

namespace {
// Records of every kind, as a long run gives them: ids in order, numbers with all their digits.
std::vector<CollisionRecord> made(int n) {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<CollisionRecord> records;
  for (int id = 1; id <= n; ++id) {
    CollisionRecord r;
    r.id = id;
    r.first = id % 97 + 1;
    r.second = id % 89 + 1;
    r.withWall = id % 5 == 0;
    r.beginTime = unit(random) * 1e-3;
    r.end = static_cast<EndCriterion>(id % 4);
    r.outcome = r.end == EndCriterion::Unfinished ? Outcome::Unfinished : static_cast<Outcome>(id % 6);
    if (r.end != EndCriterion::Unfinished) r.endTime = r.beginTime + unit(random) * 1e-4;
    r.deformed = id % 3 == 0;
    r.peakForce = unit(random) * 10;
    r.minForce = -unit(random);
    r.peakOverlap = unit(random) * 1e-5;
    r.residualOverlap = unit(random) * 1e-7;
    r.referenceOverlap = id % 7 == 0 ? unit(random) * 1e-8 : 0.0;
    r.normalVelocityBegin = unit(random);
    r.normalVelocityEnd = -unit(random);
    records.push_back(r);
  }
  return records;
}
}  // namespace

TEST_CASE("the streamed collisions.csv is the in-memory writer's file, written in bounded chunks") {
  TempDir dir;
  const std::vector<CollisionRecord> records = made(60000);
  writeCollisionLog(dir.path() / "whole.csv", records);

  const RunSpec run = loadScene(sourceDir / "tests" / "scenes" / "packing_box.json").runs.front();
  auto idle = buildSimulation(run, 1);  // nothing in its log: close() adds nothing
  CollisionStream stream(dir.path() / "collisions.csv", nullptr, false);
  std::size_t mostBuffered = 0;
  for (const CollisionRecord& r : records) {
    stream.ended(r);
    mostBuffered = std::max(mostBuffered, stream.bufferedRows());
  }
  CHECK(fs::file_size(dir.path() / "collisions.csv.partial") > 0);  // the rows are on disk before close()
  stream.close(*idle);
  CHECK_FALSE(fs::exists(dir.path() / "collisions.csv.partial"));
  CHECK(stream.rows() == 60000);
  CHECK(mostBuffered > 1000);   // it gathers rows into chunks
  CHECK(mostBuffered < 15000);  // a chunk of 1 MB, rows of more than 100 bytes: not the log
  CHECK(fracviz_test::slurp(dir.path() / "collisions.csv") == fracviz_test::slurp(dir.path() / "whole.csv"));

  const CollisionTally& tally = stream.tally();
  CHECK(tally.count() == 60000);
  REQUIRE(tally.endCriteria().size() == 4);
  CHECK(tally.endCriteria()[0].first == EndCriterion::ForceVanished);  // id 1 first: the order of summary.json's keys
  CHECK(tally.endCriteria()[0].second == 15000);
  CHECK(tally.records().empty());
}

TEST_CASE("a stream killed after a checkpoint continues from it to the file of the uninterrupted one") {
  TempDir dir;
  const std::vector<CollisionRecord> records = made(30000);
  const RunSpec run = loadScene(sourceDir / "tests" / "scenes" / "packing_box.json").runs.front();
  auto idle = buildSimulation(run, 1);
  fs::create_directories(dir.path() / "whole");
  fs::create_directories(dir.path() / "killed");
  for (bool listed : {false, true}) {
    CollisionStream whole(dir.path() / "whole" / "collisions.csv", nullptr, listed);
    for (const CollisionRecord& r : records) whole.ended(r);
    whole.close(*idle);

    StateWriter checkpoint;
    {
      CollisionStream first(dir.path() / "collisions.csv", nullptr, listed);
      for (int k = 0; k < 12345; ++k) first.ended(records[static_cast<std::size_t>(k)]);
      first.save(checkpoint);
      for (int k = 12345; k < 20000; ++k) first.ended(records[static_cast<std::size_t>(k)]);  // past the checkpoint
      StateWriter later;
      first.save(later);  // those rows on disk too, as a run killed later leaves them
      fs::copy_file(dir.path() / "collisions.csv.partial", dir.path() / "killed" / "collisions.csv.partial",
                    fs::copy_options::overwrite_existing);
    }
    StateReader in(checkpoint.bytes());
    CollisionStream restarted(dir.path() / "killed" / "collisions.csv", nullptr, listed, in);
    in.expectEnd();
    CHECK(restarted.rows() == 12345);
    for (std::size_t k = 12345; k < records.size(); ++k) restarted.ended(records[k]);
    restarted.close(*idle);
    CHECK(fracviz_test::slurp(dir.path() / "killed" / "collisions.csv") ==
          fracviz_test::slurp(dir.path() / "whole" / "collisions.csv"));
    CHECK(restarted.tally().count() == whole.tally().count());
    CHECK(restarted.tally().endCriteria() == whole.tally().endCriteria());
    CHECK(restarted.tally().outcomes() == whole.tally().outcomes());
    CHECK(rowsOf(restarted.tally().records()) == rowsOf(whole.tally().records()));
    CHECK(restarted.tally().records().size() == (listed ? records.size() : 0));
  }
}

namespace {
// run.h5's /collisions as h5dump shows it: the rows' bytes in the table's own (packed) type.
std::vector<unsigned char> collisionTable(const fs::path& file) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  hid_t d = H5Dopen2(f, "collisions", H5P_DEFAULT);
  REQUIRE(d >= 0);
  hid_t type = H5Dget_type(d);
  hid_t space = H5Dget_space(d);
  const auto rows = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
  std::vector<unsigned char> bytes(rows * H5Tget_size(type));
  if (rows > 0) CHECK(H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) >= 0);
  H5Sclose(space);
  H5Tclose(type);
  H5Dclose(d);
  H5Fclose(f);
  return bytes;
}
}  // namespace

TEST_CASE("a run stopped in the middle of a collision and restarted writes the uninterrupted run's collision files") {
  // box3d's sphere is on the floor at t = 0.089 s: the stop logs it as unfinished, the restart
  // continues it, and the checkpoint's position cuts collisions.csv and run.h5's rows back.
  TempDir dir;
  const std::string scene = (sourceDir / "scenes" / "box3d.json").string();
  REQUIRE(fracviz_test::fracviz({scene, "-o", "whole", "--quiet", "--no-figures", "--checkpoint-every", "0.01"}, dir.path())
              .exitCode == 0);
  REQUIRE(fracviz_test::fracviz({scene, "-o", "pieces", "--quiet", "--no-figures", "--checkpoint-every", "0.01", "--until",
                                 "0.089"},
                                dir.path())
              .exitCode == 0);
  const std::string stopped = fracviz_test::slurp(dir.path() / "pieces" / "base" / "collisions.csv");
  CHECK(stopped.find("unfinished") != std::string::npos);
  CHECK_FALSE(fs::exists(dir.path() / "pieces" / "base" / "run.h5.collisions.partial"));
  REQUIRE(fracviz_test::fracviz({"--restart", (dir.path() / "pieces" / "checkpoint.h5").string(), "--quiet", "--no-figures"},
                                dir.path())
              .exitCode == 0);
  const std::string whole = fracviz_test::slurp(dir.path() / "whole" / "base" / "collisions.csv");
  CHECK(std::count(whole.begin(), whole.end(), '\n') > 30);
  CHECK(fracviz_test::slurp(dir.path() / "pieces" / "base" / "collisions.csv") == whole);
  CHECK(collisionTable(dir.path() / "pieces" / "base" / "run.h5") == collisionTable(dir.path() / "whole" / "base" / "run.h5"));
  CHECK(fracviz_test::slurp(dir.path() / "pieces" / "summary.json") == fracviz_test::slurp(dir.path() / "whole" / "summary.json"));
  for (const auto& entry : fs::directory_iterator(dir.path() / "pieces" / "base"))
    CHECK(entry.path().extension() != ".partial");
}
