#include "engine/world/TouchingPairs.hpp"

namespace fracviz {

bool TouchingPairs::moved(const Eigen::Matrix3Xd& position) const {
  if (built_.cols() != position.cols()) return true;
  const double limit = 0.45 * skin_ * (0.45 * skin_);
  for (Eigen::Index i = 0; i < position.cols(); ++i)
    if (!((position.col(i) - built_.col(i)).squaredNorm() < limit)) return true;  // NaN too
  return false;
}

void TouchingPairs::find(const Eigen::Matrix3Xd& position, const std::vector<double>& radius,
                         std::vector<std::pair<int, int>>& pairs) {
  if (!(skin_ > 0)) {  // no list: the cells at every call
    cells_.findPairs(position, radius, 0.0, pairs);
    return;
  }
  if (moved(position)) {
    cells_.findPairs(position, radius, skin_, near_);
    built_ = position;
    ++builds_;
  }
  pairs.clear();
  for (const auto& [i, j] : near_) {
    const double reach = radius[i] + radius[j] + 0.0;  // LinkedCells::findPairs's test with no margin
    if ((position.col(j) - position.col(i)).squaredNorm() < reach * reach) pairs.emplace_back(i, j);
  }
}

}  // namespace fracviz
