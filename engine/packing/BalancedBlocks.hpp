#pragma once
// Contiguous blocks of a parallel loop's iterations, one per thread, sized to the threads' measured
// speed: a core that runs slower (another tenant on a shared machine, a lower clock) gets fewer
// iterations, so that the threads reach the loop's barrier together. On the 2-core machine of
// docs/performance.md one core is often 1.3-1.8 times slower than the other for seconds at a time
// ("Balanced blocks"). PackingWorld's results do not depend on the blocks (its sums run in a fixed
// order whatever thread computes them), only its speed does.
#include <cstddef>
#include <utility>
#include <vector>

namespace fracviz {

class BalancedBlocks {
 public:
  // Steps recorded between two rebalances, and the smallest share of a block (of an equal one):
  // every thread keeps some work, so that its speed stays measured.
  static constexpr int period = 8;
  static constexpr double smallestShare = 0.25;

  explicit BalancedBlocks(int threads = 1);

  int threads() const { return static_cast<int>(start_.size()) - 1; }
  // Thread t's block [from, to) of n iterations in a team of `team` threads: equal blocks until the
  // first rebalance, and whenever the team is not threads() strong (a nested region gets one).
  std::pair<long, long> of(int thread, int team, long n) const;
  // The seconds thread t was busy in its block in this step (each thread its own slot), for a team
  // of threads() threads.
  void record(int thread, double seconds);
  // Once the threads' busy time is recorded: after every `period` steps each thread's share moves
  // halfway to its share of the speeds measured over them (iterations per second).
  void rebalance();

  // The shares, summing to 1 (tests, bench).
  std::vector<double> shares() const;

 private:
  std::vector<double> start_;  // cumulative shares: start_[t] to start_[t + 1] is thread t's
  std::vector<double> busy_;   // per thread, seconds since the last rebalance
  int recorded_ = 0;           // steps since then
};

}  // namespace fracviz
