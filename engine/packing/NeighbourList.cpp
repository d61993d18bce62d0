#include "engine/packing/NeighbourList.hpp"

#include "engine/packing/Parallel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace fracviz {

NeighbourList::NeighbourList(double skin, int threads)
    : skin_(skin), halfSkinSquared_(0.25 * skin * skin), threads_(threadsFor(threads)) {
  if (!(skin > 0) || !std::isfinite(skin)) throw std::invalid_argument("NeighbourList: the skin must be > 0 and finite");
}

bool NeighbourList::stale(const Eigen::Matrix3Xd& position) const {
  if (builds_ == 0 || built_.cols() != position.cols()) return true;
  const Eigen::Index n = position.cols();
  bool moved = false;
  // A non-finite position fails the comparison and rebuilds, where build() names the sphere.
  FRACVIZ_OMP(omp parallel for schedule(static) num_threads(threads_) reduction(|| : moved))
  for (Eigen::Index i = 0; i < n; ++i)
    if (movedFar(i, position.col(i))) moved = true;
  return moved;
}

void NeighbourList::build(const Eigen::Matrix3Xd& position, const std::vector<double>& radius,
                          const std::vector<Wall>& walls) {
  const Eigen::Index n = position.cols();
  const auto count = static_cast<std::size_t>(n);
  for (Eigen::Index i = 0; i < n; ++i)
    if (!position.col(i).allFinite()) {
      std::ostringstream msg;
      msg << "the position of sphere index " << i << " became non-finite";
      throw std::runtime_error(msg.str());
    }
  ++builds_;
  built_ = position;
  first_.assign(count + 1, 0);
  firstWall_.assign(count + 1, 0);
  firstIncoming_.assign(count + 1, 0);
  partner_.clear();
  wall_.clear();
  incoming_.clear();
  if (n == 0) return;

  // Cells: edge 2 max(r) + skin over the spheres' bounding box; at most 8 N + 27 of them (a sphere far
  // away from the others would otherwise ask for a huge grid: the edge grows instead).
  const double rmax = *std::max_element(radius.begin(), radius.end());
  const Eigen::Vector3d lo = position.rowwise().minCoeff(), hi = position.rowwise().maxCoeff();
  double edge = 2 * rmax + skin_;
  const double cap = 8.0 * static_cast<double>(n) + 27;
  auto along = [&](int a) {  // cells along axis a, as a double (no overflow for spheres far apart)
    const double extent = std::min(hi[a] - lo[a], std::numeric_limits<double>::max());  // inf for |x| near DBL_MAX
    return std::floor(std::min(extent / edge, cap)) + 1;
  };
  while (along(0) * along(1) * along(2) > cap) edge *= 2;
  std::int64_t dims[3];
  for (int a = 0; a < 3; ++a) dims[a] = static_cast<std::int64_t>(along(a));
  auto axisCell = [&](Eigen::Index i, int a) {
    const auto c = static_cast<std::int64_t>(std::floor((position(a, i) - lo[a]) / edge));
    return std::clamp<std::int64_t>(c, 0, dims[a] - 1);
  };
  const std::int64_t cells = dims[0] * dims[1] * dims[2];
  cellOf_.resize(count);
  cellStart_.assign(static_cast<std::size_t>(cells) + 1, 0);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::int64_t c = (axisCell(i, 0) * dims[1] + axisCell(i, 1)) * dims[2] + axisCell(i, 2);
    cellOf_[static_cast<std::size_t>(i)] = c;
    ++cellStart_[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 0; c < static_cast<std::size_t>(cells); ++c) cellStart_[c + 1] += cellStart_[c];
  cellSpheres_.resize(count);
  {
    std::vector<std::size_t> fill(cellStart_.begin(), cellStart_.end() - 1);
    for (Eigen::Index i = 0; i < n; ++i)  // increasing i within each cell
      cellSpheres_[fill[static_cast<std::size_t>(cellOf_[static_cast<std::size_t>(i)])]++] = static_cast<int>(i);
  }

  // The pairs of sphere i: partners j > i in the 27 cells around it, visited (count, then fill) by
  // the same loop.
  auto visit = [&](Eigen::Index i, auto&& found) {
    const std::int64_t c = cellOf_[static_cast<std::size_t>(i)];
    const std::int64_t cz = c % dims[2], cy = (c / dims[2]) % dims[1], cx = c / (dims[1] * dims[2]);
    const Eigen::Vector3d xi = position.col(i);
    const double ri = radius[static_cast<std::size_t>(i)];
    for (std::int64_t x = std::max<std::int64_t>(cx - 1, 0); x <= std::min(cx + 1, dims[0] - 1); ++x)
      for (std::int64_t y = std::max<std::int64_t>(cy - 1, 0); y <= std::min(cy + 1, dims[1] - 1); ++y)
        for (std::int64_t z = std::max<std::int64_t>(cz - 1, 0); z <= std::min(cz + 1, dims[2] - 1); ++z) {
          const auto cell = static_cast<std::size_t>((x * dims[1] + y) * dims[2] + z);
          for (std::size_t k = cellStart_[cell]; k < cellStart_[cell + 1]; ++k) {
            const int j = cellSpheres_[k];
            if (j <= i) continue;
            const double reach = ri + radius[static_cast<std::size_t>(j)] + skin_;
            if ((position.col(j) - xi).squaredNorm() < reach * reach) found(j);
          }
        }
  };
  auto nearWall = [&](Eigen::Index i, std::size_t w) {
    return walls[w].distance(position.col(i)) < radius[static_cast<std::size_t>(i)] + skin_;
  };
  FRACVIZ_OMP(omp parallel for schedule(static) num_threads(threads_))
  for (Eigen::Index i = 0; i < n; ++i) {
    std::size_t pairs = 0, nearby = 0;
    visit(i, [&](int) { ++pairs; });
    for (std::size_t w = 0; w < walls.size(); ++w) nearby += nearWall(i, w) ? 1 : 0;
    first_[static_cast<std::size_t>(i) + 1] = static_cast<std::uint32_t>(pairs);  // < 27 cells' spheres
    firstWall_[static_cast<std::size_t>(i) + 1] = static_cast<std::uint32_t>(nearby);
  }
  std::size_t pairs = 0, nearWalls = 0;
  for (std::size_t i = 0; i < count; ++i) {
    pairs += first_[i + 1];
    nearWalls += firstWall_[i + 1];
    if (pairs > UINT32_MAX || nearWalls > UINT32_MAX)
      throw std::runtime_error("the neighbour list would hold more than 2^32 - 1 entries");
    first_[i + 1] = static_cast<std::uint32_t>(pairs);
    firstWall_[i + 1] = static_cast<std::uint32_t>(nearWalls);
  }
  partner_.resize(first_[count]);
  wall_.resize(firstWall_[count]);
  FRACVIZ_OMP(omp parallel for schedule(static) num_threads(threads_))
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::size_t begin = first_[static_cast<std::size_t>(i)];
    std::size_t at = begin;
    visit(i, [&](int j) { partner_[at++] = j; });
    std::sort(partner_.begin() + static_cast<std::ptrdiff_t>(begin), partner_.begin() + static_cast<std::ptrdiff_t>(at));
    std::size_t w = firstWall_[static_cast<std::size_t>(i)];
    for (std::size_t k = 0; k < walls.size(); ++k)
      if (nearWall(i, k)) wall_[w++] = static_cast<int>(k);
  }

  // Transposed rows, in increasing entry order.
  for (int j : partner_) ++firstIncoming_[static_cast<std::size_t>(j) + 1];
  for (std::size_t j = 0; j < count; ++j) firstIncoming_[j + 1] += firstIncoming_[j];
  incoming_.resize(partner_.size());
  lowestOwner_.resize(count);
  for (std::size_t j = 0; j < count; ++j) lowestOwner_[j] = static_cast<int>(j);
  std::vector<std::uint32_t> fill(firstIncoming_.begin(), firstIncoming_.end() - 1);
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t e = first_[i]; e < first_[i + 1]; ++e) {
      const auto j = static_cast<std::size_t>(partner_[e]);
      if (fill[j] == firstIncoming_[j]) lowestOwner_[j] = static_cast<int>(i);  // owners come in increasing order
      incoming_[fill[j]++] = static_cast<std::uint32_t>(e);
    }
}

}  // namespace fracviz
