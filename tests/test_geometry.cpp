// Contact geometry (docs/physics.md, "Geometry of a contact"): lens geometry, the contact point, the local frame,
// the relative velocity at the contact point, and the linked-cell search.
#include "engine/core/ContactFrame.hpp"
#include "engine/core/ContactGeometry.hpp"
#include "engine/world/LinkedCells.hpp"
#include "engine/world/TouchingPairs.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace fracviz;

namespace {
Vec3 randomUnit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}
}  // namespace

TEST_CASE("eq05 width and eq12/eq13 contact point agree with the lens geometry of two spheres") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> radius(1e-3, 2e-2), fraction(1e-4, 0.5);
  for (int k = 0; k < 200; ++k) {
    const double ri = radius(rng), rj = radius(rng);
    const double overlap = fraction(rng) * std::min(ri, rj);
    const Vec3 xi(0.1, -0.2, 0.3);
    const Vec3 n = randomUnit(rng);
    const double d = ri + rj - overlap;
    const Vec3 xj = xi + d * n;
    const ContactGeometry g = sphereSphere(xi, ri, xj, rj);
    CHECK(g.overlap == Approx(overlap).epsilon(1e-9));
    // Plane of intersection at distance x from centre i (independent lens formula).
    const double x = (d * d + ri * ri - rj * rj) / (2 * d);
    const double halfWidth = std::sqrt(ri * ri - x * x);
    CHECK(g.width == Approx(2 * halfWidth).epsilon(1e-9));
    // The same circle seen from sphere j.
    CHECK(g.width == Approx(2 * std::sqrt(rj * rj - (d - x) * (d - x))).epsilon(1e-9));
    // C lies on the radical plane: equal power with respect to both spheres.
    const Vec3 c = g.point;
    CHECK((c - xi).squaredNorm() - ri * ri == Approx((c - xj).squaredNorm() - rj * rj).margin(1e-15));
    CHECK((g.branchI - (c - xi)).norm() < 1e-15);
    CHECK((g.branchJ - (c - xj)).norm() < 1e-15);
  }
}

TEST_CASE("at the begin of a contact the point is eq07's weighted mean and the width is zero") {
  const Vec3 xi(0, 0, 0), xj(0.03, 0, 0);
  const ContactGeometry g = sphereSphere(xi, 0.01, xj, 0.02);
  CHECK(g.overlap == Approx(0.0).margin(1e-15));
  CHECK(g.width == 0.0);
  const Vec3 eq07 = (0.01 * xj + 0.02 * xi) / 0.03;
  CHECK((g.point - eq07).norm() < 1e-15);
}

TEST_CASE("sphere-wall: eq16 overlap, eq17 width as the chord of the cut, the point on the wall plane as eq12's limit") {
  Wall wall;
  wall.point = Vec3(0, 0, 0.1);
  wall.normal = Vec3(0, 0, 1);
  const double r = 0.01, dist = 0.007;
  const ContactGeometry g = sphereWall(Vec3(0.2, 0.3, 0.1 + dist), r, wall);
  CHECK(g.overlap == Approx(r - dist));
  CHECK(g.width == Approx(2 * std::sqrt(r * r - dist * dist)));
  CHECK((g.normal - Vec3(0, 0, -1)).norm() < 1e-15);
  CHECK(g.point.z() == Approx(0.1).margin(1e-15));  // on the wall, where the chord of eq17 is
  // The sphere-sphere point (eq12) against ever larger spheres tends to it.
  for (const double big : {1.0, 1e3, 1e6}) {
    const Vec3 xi(0.2, 0.3, 0.1 + dist), xj = xi - (r + big - (r - dist)) * Vec3::UnitZ();
    const ContactGeometry s = sphereSphere(xi, r, xj, big);
    CHECK(s.overlap == Approx(g.overlap));
    CHECK(std::abs(s.point.z() - g.point.z()) <= (r - dist) * r / big);  // zeta (r_i - zeta/2) / (r_i + r_j - zeta)
  }
}

TEST_CASE("any rigid motion of a touching pair gives zero relative velocity at the contact point") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const double ri = 0.01 + 0.01 * std::abs(u(rng)), rj = 0.005 + 0.01 * std::abs(u(rng));
    const Vec3 xi(u(rng), u(rng), u(rng));
    const Vec3 xj = xi + (ri + rj - 0.1 * std::min(ri, rj) * std::abs(u(rng))) * randomUnit(rng);
    const Vec3 V(u(rng), u(rng), u(rng)), Omega = 50.0 * Vec3(u(rng), u(rng), u(rng)), pivot(u(rng), u(rng), u(rng));
    const Vec3 vi = V + Omega.cross(xi - pivot), vj = V + Omega.cross(xj - pivot);
    const ContactGeometry g = sphereSphere(xi, ri, xj, rj);
    const RelativeVelocity rel = relativeVelocity(g, vi, Omega, vj, Omega);
    const double scale = V.norm() + Omega.norm() * 2.0;
    CHECK(rel.total.norm() < 1e-12 * scale);
    CHECK(std::abs(rel.normal) < 1e-12 * scale);
    // eq10 read literally (s_ji = +|zeta~~| e_zeta, eq11) adds w_j x (C - x_j) instead of
    // subtracting it; that form is not invariant, which is why the engine does not use it.
    const Vec3 literal = vi - vj + Omega.cross(g.point - xi) + Omega.cross(g.point - xj);
    CHECK(literal.norm() > 1e-3 * Omega.norm() * std::min(ri, rj));
  }
}

TEST_CASE("eq02/eq03 frame: orthonormal, right-handed, eq02 where regular, continuous through the z axis") {
  const Vec3 n = Vec3(0.3, -0.5, 0.8).normalized();
  const ContactFrame f = ContactFrame::atBegin(n);
  const Vec3 eq02 = Vec3(n.y(), -n.x(), 0) / std::hypot(n.x(), n.y());
  CHECK((f.eta - eq02).norm() < 1e-15);
  CHECK((f.xi - f.eta.cross(f.zeta)).norm() < 1e-15);
  CHECK((f.matrix() * f.matrix().transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-14);
  CHECK(f.xi.cross(f.eta).dot(f.zeta) == Approx(1.0));

  // Exactly along z (every contact of the column scene): eq02 is 0/0, the fallback is a valid frame.
  const ContactFrame up = ContactFrame::atBegin(Vec3::UnitZ());
  CHECK((up.matrix() * up.matrix().transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-14);
  CHECK(up.xi.allFinite());

  // A contact whose normal sweeps across the z axis: the transported frame never jumps.
  ContactFrame moving = ContactFrame::atBegin(Vec3(std::sin(-0.5), 0, std::cos(-0.5)));
  const double dTheta = 1e-3;
  double worstJump = 0;
  for (double theta = -0.5 + dTheta; theta <= 0.5; theta += dTheta) {
    const Vec3 normal(std::sin(theta), 0, std::cos(theta));
    const ContactFrame next = moving.transported(normal);
    worstJump = std::max(worstJump, (next.eta - moving.eta).norm() + (next.xi - moving.xi).norm());
    CHECK(std::abs(next.eta.dot(normal)) < 1e-12);
    moving = next;
  }
  CHECK(worstJump < 3 * dTheta);
}

TEST_CASE("linked cells find exactly the touching pairs that a brute-force search finds") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 0.2), rad(0.004, 0.012);
  const int n = 400;
  Eigen::Matrix3Xd x(3, n);
  std::vector<double> r(n);
  for (int i = 0; i < n; ++i) {
    x.col(i) = Vec3(u(rng), u(rng), u(rng) - 0.1);
    r[i] = rad(rng);
  }
  LinkedCells cells;
  std::vector<std::pair<int, int>> found;
  cells.findPairs(x, r, 0.001, found);
  std::vector<std::pair<int, int>> brute;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((x.col(j) - x.col(i)).norm() < r[i] + r[j] + 0.001) brute.emplace_back(i, j);
  REQUIRE(brute.size() > 50);
  CHECK(found == brute);
}

TEST_CASE("the touching pairs of a Verlet list are the cells' pairs at every call; the list is built again after a move of 0.45 skin") {
  std::mt19937 rng(11);
  const int n = 600;
  std::uniform_real_distribution<double> place(0.0, 0.05), rad(1e-3, 3e-3), speed(-1.0, 1.0);
  Eigen::Matrix3Xd x(3, n), v(3, n);
  std::vector<double> r(n);
  for (int i = 0; i < n; ++i) {
    x.col(i) = Vec3(place(rng), place(rng), place(rng));
    v.col(i) = Vec3(speed(rng), speed(rng), speed(rng));
    r[i] = rad(rng);
  }
  const double skin = 0.2 * 1e-3;
  TouchingPairs touching(skin);
  LinkedCells cells;
  std::vector<std::pair<int, int>> listed, searched;
  std::size_t calls = 0, pairs = 0;
  const double move = 0.02 * skin;  // per call, at the fastest: |v| <= sqrt(3)
  for (int call = 0; call < 400; ++call, ++calls) {
    touching.find(x, r, listed);
    cells.findPairs(x, r, 0.0, searched);
    REQUIRE(listed == searched);
    pairs += listed.size();
    x += move * v;
  }
  CHECK(pairs > 400 * 50);  // the spheres do touch
  // Each sphere moves at most 0.035 skin per call: a build lasts at least 12 calls.
  CHECK(touching.builds() > 1);
  CHECK(touching.builds() <= calls / 12 + 1);

  // One sphere, from where a list was built: 0.44 skin keeps the list, 0.46 builds it again.
  TouchingPairs fresh(skin);
  fresh.find(x, r, listed);
  REQUIRE(fresh.builds() == 1);
  Eigen::Matrix3Xd moved = x;
  moved.col(0) += Vec3(0.44 * skin, 0, 0);
  fresh.find(moved, r, listed);
  CHECK(fresh.builds() == 1);
  cells.findPairs(moved, r, 0.0, searched);
  CHECK(listed == searched);
  moved.col(0) = x.col(0) + Vec3(0.46 * skin, 0, 0);
  fresh.find(moved, r, listed);
  CHECK(fresh.builds() == 2);
  cells.findPairs(moved, r, 0.0, searched);
  CHECK(listed == searched);
}
