// engine/packing/BalancedBlocks.hpp: contiguous blocks that follow the threads' measured speed.
#include "engine/packing/BalancedBlocks.hpp"

#include <catch2/catch.hpp>

#include <stdexcept>

using namespace fracviz;

namespace {
// `period` steps in which thread t takes share_t n iterations at `cost[t]` seconds each.
void steps(BalancedBlocks& b, long n, const std::vector<double>& cost) {
  for (int s = 0; s < BalancedBlocks::period; ++s) {
    for (int t = 0; t < b.threads(); ++t) {
      const auto [from, to] = b.of(t, b.threads(), n);
      b.record(t, static_cast<double>(to - from) * cost[static_cast<std::size_t>(t)]);
    }
    b.rebalance();
  }
}
}  // namespace

TEST_CASE("balanced blocks: equal and contiguous at first, and for a team of another size", "[packing]") {
  const BalancedBlocks three(3);
  CHECK(three.of(0, 3, 10) == std::pair<long, long>{0, 3});
  CHECK(three.of(1, 3, 10) == std::pair<long, long>{3, 7});
  CHECK(three.of(2, 3, 10) == std::pair<long, long>{7, 10});
  CHECK(three.of(0, 1, 10) == std::pair<long, long>{0, 10});  // a nested region: one thread does all
  CHECK(three.of(1, 2, 10) == std::pair<long, long>{5, 10});
  CHECK(BalancedBlocks(1).of(0, 1, 7) == std::pair<long, long>{0, 7});
  CHECK_THROWS_AS(BalancedBlocks(0), std::invalid_argument);
}

TEST_CASE("balanced blocks: after each period a share moves halfway to the thread's share of the speeds",
          "[packing]") {
  BalancedBlocks b(2);
  // Thread 0 busy 2 s per step and thread 1 1 s, on equal halves: speeds 1 : 2.
  for (int s = 1; s < BalancedBlocks::period; ++s) {
    b.record(0, 2.0);
    b.record(1, 1.0);
    b.rebalance();
    REQUIRE(b.shares() == std::vector<double>{0.5, 0.5});  // not before the period is over
  }
  b.record(0, 2.0);
  b.record(1, 1.0);
  b.rebalance();
  CHECK(b.shares()[0] == Approx(0.5 * (0.5 + 1.0 / 3)).epsilon(1e-12));
  CHECK(b.shares()[1] == Approx(0.5 * (0.5 + 2.0 / 3)).epsilon(1e-12));
  CHECK(b.of(0, 2, 1200) == std::pair<long, long>{0, 500});
  CHECK(b.of(1, 2, 1200) == std::pair<long, long>{500, 1200});
  // A period with a thread that did not record (too short to time) keeps the blocks.
  for (int s = 0; s < BalancedBlocks::period; ++s) {
    b.record(0, 1.0);
    b.rebalance();
  }
  CHECK(b.shares()[0] == Approx(0.5 * (0.5 + 1.0 / 3)).epsilon(1e-12));
}

TEST_CASE("balanced blocks: a thread that is slower per iteration ends with fewer, in proportion", "[packing]") {
  BalancedBlocks b(3);
  for (int period = 0; period < 30; ++period) steps(b, 100000, {3e-9, 1e-9, 2e-9});
  // Speeds 1/3 : 1 : 1/2 of 11/6 (to the blocks' rounding to whole iterations, 1e-5 here).
  CHECK(b.shares()[0] == Approx(2.0 / 11).epsilon(1e-4));
  CHECK(b.shares()[1] == Approx(6.0 / 11).epsilon(1e-4));
  CHECK(b.shares()[2] == Approx(3.0 / 11).epsilon(1e-4));
  CHECK(b.of(2, 3, 100000).second == 100000);
  // One 100 times slower keeps about a quarter of an equal block (the floor applies before the
  // shares are normalised), so that it stays timed; its speed alone would give it 1/101.
  BalancedBlocks slow(2);
  for (int period = 0; period < 30; ++period) steps(slow, 100000, {100e-9, 1e-9});
  CHECK(slow.shares()[0] > 0.11);
  CHECK(slow.shares()[0] < 0.125);
}
