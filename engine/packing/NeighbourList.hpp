#pragma once
// Verlet neighbour list with a skin (the packing engine): every sphere pair closer than r_i + r_j + skin, and
// every sphere closer to a wall than r_i + skin. Built in O(N) by binning the spheres into cells of
// edge 2 max(r) + skin (a counting sort) and comparing each sphere with the 27 cells around it;
// kept until some sphere has moved more than skin / 2 since the build, so that no pair can come
// into contact unseen in between (two spheres close by at most twice that).
//
// Layout for streaming: a half list in compressed rows. The partners of sphere i (all > i, in
// increasing order) are partner()[first(i) .. first(i + 1)); entry e is the pair (owner(e), partner(e)).
// The transposed rows list, for every sphere j, the entries whose partner is j (increasing e), so a
// loop over spheres can gather both sides of its pairs without two threads writing one sphere.
#include "engine/core/Body.hpp"

#include <cstdint>
#include <vector>

namespace fracviz {

class NeighbourList {
 public:
  // skin > 0, in m. threads: as threadsFor (engine/packing/Parallel.hpp).
  explicit NeighbourList(double skin, int threads = 0);

  void build(const Eigen::Matrix3Xd& position, const std::vector<double>& radius, const std::vector<Wall>& walls);
  // Largest displacement of a sphere since the last build exceeds skin / 2 (or there was no build).
  bool stale(const Eigen::Matrix3Xd& position) const;
  // Sphere i, now at x, has moved more than skin / 2 since the last build (true for a non-finite x).
  // For loops that check as they move the spheres; needs a build.
  bool movedFar(Eigen::Index i, const Vec3& x) const { return !((x - built_.col(i)).squaredNorm() <= halfSkinSquared_); }

  double skin() const { return skin_; }
  std::size_t builds() const { return builds_; }
  const Eigen::Matrix3Xd& builtAt() const { return built_; }  // the positions of the last build (a checkpoint's)
  std::size_t spheres() const { return first_.empty() ? 0 : first_.size() - 1; }

  // Sphere pairs: entries first(i) .. first(i + 1) - 1 belong to sphere i.
  std::size_t pairCount() const { return partner_.size(); }
  std::size_t first(std::size_t i) const { return first_[i]; }
  int partner(std::size_t e) const { return partner_[e]; }
  // Entries whose partner is sphere j: incoming()[firstIncoming(j) .. firstIncoming(j + 1)).
  std::size_t firstIncoming(std::size_t j) const { return firstIncoming_[j]; }
  std::size_t incoming(std::size_t k) const { return incoming_[k]; }
  // The smallest sphere that lists j as a partner (j itself if none): a loop in increasing sphere
  // order has computed every pair of j once it reaches j, if it started at or below this.
  int lowestOwner(std::size_t j) const { return lowestOwner_[j]; }
  // Sphere-wall entries: firstWall(i) .. firstWall(i + 1) - 1 belong to sphere i, wall index wall(e).
  std::size_t wallPairCount() const { return wall_.size(); }
  std::size_t firstWall(std::size_t i) const { return firstWall_[i]; }
  int wall(std::size_t e) const { return wall_[e]; }

 private:
  double skin_;
  double halfSkinSquared_;
  int threads_;
  std::size_t builds_ = 0;
  Eigen::Matrix3Xd built_;  // positions at the last build
  // 32-bit rows: half the bytes a step streams through (at most 2^32 - 1 entries: build() checks).
  std::vector<std::uint32_t> first_, firstIncoming_, incoming_, firstWall_;
  std::vector<int> partner_, wall_, lowestOwner_;
  // Cells (scratch, kept to avoid allocating at every build).
  std::vector<std::int64_t> cellOf_;
  std::vector<std::size_t> cellStart_;
  std::vector<int> cellSpheres_;
  std::vector<std::size_t> count_;
};

}  // namespace fracviz
