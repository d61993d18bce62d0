#pragma once
// The sphere pairs that touch, for the event engine's search after every sub-step: a Verlet list
// with a skin (LinkedCells' pairs within r_i + r_j + skin), filtered at each call. The list is
// built again once a sphere has moved 0.45 skin from where it was at the build, so no pair can
// come into contact unseen (two spheres close by at most 0.9 skin in between). The filter is
// LinkedCells' own test with no margin, over pairs in the same order: the same pairs, in the same
// order, as a search of the cells at every call, for a fraction of its cost.
#include "engine/world/LinkedCells.hpp"

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace fracviz {

class TouchingPairs {
 public:
  explicit TouchingPairs(double skin) : skin_(skin) {}

  // Pairs (i < j) with |x_j - x_i| < r_i + r_j, in increasing (i, j) order.
  void find(const Eigen::Matrix3Xd& position, const std::vector<double>& radius, std::vector<std::pair<int, int>>& pairs);

  std::size_t builds() const { return builds_; }  // the lists built so far (tests)

 private:
  bool moved(const Eigen::Matrix3Xd& position) const;  // some sphere is 0.45 skin from built_, or no list yet

  double skin_;
  LinkedCells cells_;
  Eigen::Matrix3Xd built_;                 // the positions at the last build
  std::vector<std::pair<int, int>> near_;  // the pairs within r_i + r_j + skin there, in increasing (i, j) order
  std::size_t builds_ = 0;
};

}  // namespace fracviz
