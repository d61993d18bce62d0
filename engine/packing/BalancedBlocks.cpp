#include "engine/packing/BalancedBlocks.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fracviz {

BalancedBlocks::BalancedBlocks(int threads) {
  if (threads < 1) throw std::invalid_argument("BalancedBlocks: threads must be >= 1");
  start_.resize(static_cast<std::size_t>(threads) + 1);
  for (int t = 0; t <= threads; ++t) start_[static_cast<std::size_t>(t)] = static_cast<double>(t) / threads;
  busy_.assign(static_cast<std::size_t>(threads), 0.0);
}

std::pair<long, long> BalancedBlocks::of(int thread, int team, long n) const {
  if (team != threads()) return {n * thread / team, n * (thread + 1) / team};
  const auto t = static_cast<std::size_t>(thread);
  auto at = [&](std::size_t k) {
    return k + 1 == start_.size() ? n : std::lround(start_[k] * static_cast<double>(n));
  };
  return {at(t), at(t + 1)};
}

void BalancedBlocks::record(int thread, double seconds) { busy_[static_cast<std::size_t>(thread)] += seconds; }

void BalancedBlocks::rebalance() {
  if (++recorded_ < period) return;
  recorded_ = 0;
  const std::size_t threads = busy_.size();
  // In place (the packing engine's steps allocate nothing): busy_ becomes each thread's speed, its
  // share over its seconds, then its new share.
  double total = 0;
  for (std::size_t t = 0; t < threads; ++t) {
    if (!(busy_[t] > 0)) {  // too short to time: keep the blocks
      std::fill(busy_.begin(), busy_.end(), 0.0);
      return;
    }
    busy_[t] = (start_[t + 1] - start_[t]) / busy_[t];
    total += busy_[t];
  }
  const double floor = smallestShare / static_cast<double>(threads);
  double sum = 0;
  for (std::size_t t = 0; t < threads; ++t) {
    busy_[t] = std::max(floor, 0.5 * (start_[t + 1] - start_[t] + busy_[t] / total));
    sum += busy_[t];
  }
  for (std::size_t t = 0; t < threads; ++t) start_[t + 1] = start_[t] + busy_[t] / sum;
  start_.back() = 1;
  std::fill(busy_.begin(), busy_.end(), 0.0);
}

std::vector<double> BalancedBlocks::shares() const {
  std::vector<double> share(busy_.size());
  for (std::size_t t = 0; t < share.size(); ++t) share[t] = start_[t + 1] - start_[t];
  return share;
}

}  // namespace fracviz
