#pragma once
// Linked-cell contact search: all sphere pairs whose surfaces touch or interpenetrate.
#include <Eigen/Core>

#include <cstdint>
#include <utility>
#include <vector>

namespace fracviz {

class LinkedCells {
 public:
  // Pairs (i < j) with |x_j - x_i| < r_i + r_j + margin, in increasing (i, j) order.
  // Cells have the edge max(2 r) + margin; each sphere is compared with the 27 cells around it.
  void findPairs(const Eigen::Matrix3Xd& position, const std::vector<double>& radius, double margin,
                 std::vector<std::pair<int, int>>& pairs);

 private:
  struct Entry {
    std::uint64_t cell;
    int sphere;
  };
  std::vector<Entry> sorted_;
};

}  // namespace fracviz
