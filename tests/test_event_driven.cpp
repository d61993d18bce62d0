// The event-driven hard-sphere line (Fig. 5's comparison): exact binary restitution, a sphere on
// the plate, and a dense column surviving its inelastic collapse.
#include "engine/studies/HardSphereLine.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace fracviz;

namespace {
struct ColumnResult {
  double energyLost;
  std::size_t collisions;
  bool settled;
};

// The column of Fig. 5: np spheres (r = 1.5 mm, m = 1.41e-5 kg) touching, on a plate, at -0.5 m/s.
ColumnResult column(int np, double e, double elasticBelow, double contactDuration = 0) {
  std::vector<double> r(np, 0.0015), m(np, 1.41e-5), x(np), v(np, -0.5);
  for (int i = 0; i < np; ++i) x[i] = 0.0015 + 0.003 * i;
  HardSphereLineSettings s;
  s.restitution = s.wallRestitution = e;
  s.elasticBelow = elasticBelow;
  s.contactDuration = contactDuration;
  HardSphereLine line(r, m, x, v, 0.0, s);
  const double e0 = line.kineticEnergy();
  const bool settled = line.run();
  return {1 - line.kineticEnergy() / e0, line.collisions(), settled};
}
}  // namespace

TEST_CASE("two hard spheres: the relative velocity reverses with exactly e, momentum is kept") {
  HardSphereLineSettings s;
  s.restitution = 0.7;
  HardSphereLine line({0.01, 0.02}, {1.0, 3.0}, {0.0, 0.1}, {2.0, -1.0}, std::nullopt, s);
  REQUIRE(line.run());
  CHECK(line.collisions() == 1);
  CHECK(line.velocity(1) - line.velocity(0) == Approx(0.7 * 3.0).epsilon(1e-14));
  CHECK(1.0 * line.velocity(0) + 3.0 * line.velocity(1) == Approx(2.0 - 3.0).epsilon(1e-14));
  CHECK(line.time() == Approx((0.1 - 0.03) / 3.0).epsilon(1e-14));
}

TEST_CASE("one sphere on the plate loses 1 - e^2 of its energy") {
  const ColumnResult r = column(1, 0.945, 1e-6);
  CHECK(r.collisions == 1);
  CHECK(r.energyLost == Approx(1 - 0.945 * 0.945).epsilon(1e-12));
}

TEST_CASE("the column survives its inelastic collapse, its dissipation grows with np towards total") {
  double previous = 0;
  for (int np = 1; np <= 30; ++np) {
    const ColumnResult r = column(np, 0.945, 1e-6);
    INFO("np = " << np);
    REQUIRE(r.settled);
    CHECK(r.energyLost > previous);
    previous = r.energyLost;
  }
  CHECK(previous > 0.95);  // np = 30, np (1 - e) = 1.65
  // As np (1 - e) grows the column loses everything: np = 10 at e = 0.7 (np (1 - e) = 3).
  const ColumnResult collapse = column(10, 0.7, 1e-6);
  CHECK(collapse.settled);
  CHECK(collapse.energyLost > 0.999);
  CHECK(collapse.collisions > 1000);
  WARN("event-driven column, np = 10, e = 0.7: " << collapse.collisions << " collisions");
}

TEST_CASE("the result does not depend on the collapse cut-off speed") {
  for (int np : {5, 20, 30}) {
    const double coarse = column(np, 0.945, 1e-4).energyLost, fine = column(np, 0.945, 1e-8).energyLost;
    INFO("np = " << np);
    CHECK(coarse == Approx(fine).margin(1e-6));
  }
}

TEST_CASE("the TC model makes collisions within t_c of a body's last one elastic") {
  // In the touching column every collision happens at t = 0, inside every window: only the first
  // (sphere on plate) dissipates, so the loss is 1 - e^2 shared by all: why the column uses the
  // cut-off speed instead (docs/physics.md).
  const ColumnResult tc = column(10, 0.945, 0.0, 1e-4);
  CHECK(tc.settled);
  CHECK(tc.energyLost == Approx((1 - 0.945 * 0.945) / 10).epsilon(1e-9));
}
