#include "engine/world/LinkedCells.hpp"

#include <algorithm>
#include <cmath>

namespace fracviz {
namespace {
// 21 bits per axis, offset so that negative cell indices stay positive.
constexpr std::int64_t kOffset = 1 << 20;
std::uint64_t key(std::int64_t cx, std::int64_t cy, std::int64_t cz) {
  auto c = [](std::int64_t v) { return static_cast<std::uint64_t>((v + kOffset) & 0x1FFFFF); };
  return (c(cx) << 42) | (c(cy) << 21) | c(cz);
}
}  // namespace

void LinkedCells::findPairs(const Eigen::Matrix3Xd& position, const std::vector<double>& radius, double margin,
                            std::vector<std::pair<int, int>>& pairs) {
  pairs.clear();
  const int n = static_cast<int>(position.cols());
  if (n < 2) return;
  const double cellSize = 2.0 * *std::max_element(radius.begin(), radius.end()) + margin;
  const Eigen::Vector3d origin = position.rowwise().minCoeff();
  auto cellOf = [&](int i, int axis) {  // clamped: far-away spheres share the last cell
    const double cell = std::floor((position(axis, i) - origin[axis]) / cellSize);
    // Written so that NaN clamps too (inf / inf, a sphere more than DBL_MAX from the origin with a
    // radius near DBL_MAX): converting NaN or inf to an integer is undefined (fuzz/README.md).
    if (!(cell < static_cast<double>(kOffset - 2))) return kOffset - 2;
    return static_cast<std::int64_t>(cell);
  };
  sorted_.resize(n);
  for (int i = 0; i < n; ++i) sorted_[i] = {key(cellOf(i, 0), cellOf(i, 1), cellOf(i, 2)), i};
  std::sort(sorted_.begin(), sorted_.end(),
            [](const Entry& a, const Entry& b) { return a.cell < b.cell || (a.cell == b.cell && a.sphere < b.sphere); });

  for (int i = 0; i < n; ++i) {
    const std::int64_t cx = cellOf(i, 0), cy = cellOf(i, 1), cz = cellOf(i, 2);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy)
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const std::uint64_t k = key(cx + dx, cy + dy, cz + dz);
          auto it = std::lower_bound(sorted_.begin(), sorted_.end(), k,
                                     [](const Entry& e, std::uint64_t v) { return e.cell < v; });
          for (; it != sorted_.end() && it->cell == k; ++it) {
            const int j = it->sphere;
            if (j <= i) continue;
            const double reach = radius[i] + radius[j] + margin;
            if ((position.col(j) - position.col(i)).squaredNorm() < reach * reach) pairs.emplace_back(i, j);
          }
        }
  }
  std::sort(pairs.begin(), pairs.end());
}

}  // namespace fracviz
