// Checkpoints of the engine: a World saved mid-run and restored into a World built afresh
// from the same bodies and laws continues bit for bit as the uninterrupted one, for every normal
// law (and each range of the fractional law's a), with friction; a state that does not fit is refused.
#include "ThrownBox.hpp"

#include "engine/laws/fractional/FractionalLaw.hpp"
#include "engine/laws/KuwabaraKonoLaw.hpp"
#include "engine/laws/LinearLaw.hpp"
#include "engine/core/StateArchive.hpp"
#include "engine/laws/WaltonBraunLaw.hpp"
#include "engine/world/World.hpp"

#include <catch2/catch.hpp>

#include <cstring>

using namespace fracviz;

namespace {

// The thrown box (ThrownBox.hpp) with spin: every friction state.
struct Box {
  std::shared_ptr<const NormalLaw> law;
  bool friction = true;

  std::unique_ptr<World> make() const {
    FrictionParameters mu;
    if (friction) {
      mu.staticCoefficient = 0.4;
      mu.dynamicCoefficient = 0.3;
    }
    return testing::thrownBox(law, true, mu);
  }
};

std::vector<unsigned char> saved(const World& w) {
  StateWriter out;
  w.save(out);
  return out.bytes();
}

bool sameBits(const Eigen::Matrix3Xd& a, const Eigen::Matrix3Xd& b) {
  return a.cols() == b.cols() && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

// Runs `box` for `total` steps, and again restored from a checkpoint after `at` steps; compares.
void checkRestart(const Box& box, int at, int total, std::size_t minimumActive = 1) {
  auto uninterrupted = box.make();
  for (int k = 0; k < at; ++k) uninterrupted->step();
  const std::vector<unsigned char> checkpoint = saved(*uninterrupted);
  // The checkpoint is taken with collisions in progress, so their histories are in it.
  REQUIRE(uninterrupted->active().size() >= minimumActive);
  INFO("collisions in progress at the checkpoint: " << uninterrupted->active().size()
                                                   << ", logged: " << uninterrupted->log().size());
  for (int k = at; k < total; ++k) uninterrupted->step();

  auto restarted = box.make();
  StateReader in(checkpoint);
  restarted->restore(in);
  in.expectEnd();
  CHECK(restarted->time() == Approx(2e-6 * at).epsilon(0.5));  // events split steps: roughly at the step
  for (int k = at; k < total; ++k) restarted->step();

  CHECK(uninterrupted->log().size() + uninterrupted->active().size() >= 10);  // collisions begun
  CHECK(restarted->stepCount() == uninterrupted->stepCount());
  CHECK(restarted->eventCount() == uninterrupted->eventCount());
  CHECK(std::memcmp(&restarted->state().t, &uninterrupted->state().t, sizeof(double)) == 0);
  CHECK(sameBits(restarted->state().position, uninterrupted->state().position));
  CHECK(sameBits(restarted->state().velocity, uninterrupted->state().velocity));
  CHECK(sameBits(restarted->state().omega, uninterrupted->state().omega));
  // Everything else (histories, log, frames, friction states, counters) through the saved bytes.
  CHECK(saved(*restarted) == saved(*uninterrupted));
}

}  // namespace

TEST_CASE("a world restored from a checkpoint continues bit-identically, for every normal law") {
  const double k = 5000, c = 0.1;
  struct Case {
    const char* name;
    std::shared_ptr<const NormalLaw> law;
  };
  const ConversionDegreeRule byCluster{ConversionDegreeRule::Kind::Derivative, 0.3, 0.3, 0.95};
  const std::vector<Case> cases{
      {"linear with tension", std::make_shared<LinearLaw>(k, c, true)},
      {"linear clipped", std::make_shared<LinearLaw>(k, c, false)},
      {"kuwabara-kono", std::make_shared<KuwabaraKonoLaw>(1.39e6, 33.8)},
      {"walton-braun", std::make_shared<WaltonBraunLaw>(3924, 15697)},
      {"fractional a = 0.3", std::make_shared<FractionalLaw>(k, c, 0.3)},
      {"fractional a = 0.3, paper scheme", std::make_shared<FractionalLaw>(k, c, 0.3, FractionalScheme::Paper)},
      {"fractional a = 1.4", std::make_shared<FractionalLaw>(k, c, 1.4)},
      {"fractional a = -0.5", std::make_shared<FractionalLaw>(k, c, -0.5)},
      {"fractional a = 0 (elastic)", std::make_shared<FractionalLaw>(k, c, 0.0)},
      {"fractional, a by cluster size", std::make_shared<FractionalLaw>(k, c, byCluster)},
  };
  for (const Case& law : cases) {
    SECTION(law.name) { checkRestart(Box{law.law, true}, 900, 1800); }
  }
}

TEST_CASE("a frictionless world restored from a checkpoint continues bit-identically") {
  checkRestart(Box{std::make_shared<FractionalLaw>(5000, 0.1, 0.3), false}, 900, 1800);
}

TEST_CASE("a checkpoint taken right after the start continues bit-identically") {
  checkRestart(Box{std::make_shared<LinearLaw>(5000, 0.1, false), true}, 0, 1000, 0);
}

TEST_CASE("a saved world that does not fit is refused with what did not fit") {
  const Box box{std::make_shared<FractionalLaw>(5000, 0.1, 0.3), true};
  auto world = box.make();
  for (int k = 0; k < 900; ++k) world->step();
  const std::vector<unsigned char> bytes = saved(*world);

  SECTION("truncated") {
    const std::vector<unsigned char> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(bytes.size() / 2));
    StateReader in(cut);
    CHECK_THROWS_WITH(box.make()->restore(in), Catch::Contains("ends early"));
  }
  SECTION("another scene") {
    std::vector<Sphere> one{Sphere::solid(1, 0.003, 1e-4)};
    MotionState s;
    s.position = Eigen::Matrix3Xd::Zero(3, 1);
    s.velocity = s.omega = s.position;
    auto law = std::make_shared<FractionalLaw>(5000, 0.1, 0.3);
    World other(one, {}, s, Interactions{law, law, {}, {}}, WorldSettings{});
    StateReader in(bytes);
    CHECK_THROWS_WITH(other.restore(in), Catch::Contains("holds 27 spheres and 6 walls; this scene has 1 and 0"));
  }
  SECTION("not a saved world") {
    std::vector<unsigned char> garbage(bytes.size(), 0x5a);
    StateReader in(garbage);
    CHECK_THROWS_WITH(box.make()->restore(in), Catch::Contains("expected a saved world"));
  }
  SECTION("bytes left over") {
    std::vector<unsigned char> longer = bytes;
    longer.push_back(0);
    StateReader in(longer);
    auto restored = box.make();
    restored->restore(in);
    CHECK_THROWS_WITH(in.expectEnd(), Catch::Contains("1 bytes left over"));
  }
}
