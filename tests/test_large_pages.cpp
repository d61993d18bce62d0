// The collision log's allocator (engine/contact/LargePageAllocator): blocks of 2 MiB and more aligned to
// 2 MiB and advised for huge pages, smaller ones as std::allocator's; a log grown across the
// threshold keeps its records.
#include "engine/contact/CollisionLog.hpp"
#include "engine/contact/LargePageAllocator.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace {

using fracviz::LargePageAllocator;

// The VmFlags of the mapping that holds `address` in /proc/self/smaps ("" where there is none).
std::string mappingFlags(const void* address) {
  const auto a = reinterpret_cast<std::uintptr_t>(address);
  std::ifstream smaps("/proc/self/smaps");
  std::string line;
  bool inside = false;
  while (std::getline(smaps, line)) {
    std::uintptr_t from = 0, to = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> from >> dash >> to && dash == '-') {  // a mapping's first line: from-to perms ...
      inside = from <= a && a < to;
    } else if (inside && line.rfind("VmFlags:", 0) == 0) {
      return line.substr(8) + " ";
    }
  }
  return "";
}

}  // namespace

TEST_CASE("a large-page block is aligned to 2 MiB and advised for huge pages, a small one is not") {
  LargePageAllocator<double> allocator;
  constexpr std::size_t largeCount = 300'000;  // 2.4 MB
  double* large = allocator.allocate(largeCount);
  for (std::size_t k = 0; k < largeCount; ++k) large[k] = static_cast<double>(k);
  CHECK(reinterpret_cast<std::uintptr_t>(large) % fracviz::largePages::size == 0);
  CHECK(large[largeCount - 1] == static_cast<double>(largeCount - 1));
  if (std::filesystem::exists("/sys/kernel/mm/transparent_hugepage/enabled")) {
    INFO("VmFlags of the block's mapping: " << mappingFlags(large));
    CHECK(mappingFlags(large).find(" hg ") != std::string::npos);  // madvise(MADV_HUGEPAGE)
  }
  allocator.deallocate(large, largeCount);

  constexpr std::size_t smallCount = 1000;
  double* small = allocator.allocate(smallCount);
  small[smallCount - 1] = 1.5;
  CHECK(small[smallCount - 1] == 1.5);
  allocator.deallocate(small, smallCount);

  CHECK_THROWS_AS(allocator.allocate(std::numeric_limits<std::size_t>::max() / sizeof(double)), std::bad_array_new_length);
}

TEST_CASE("a collision log grown from small blocks to large ones keeps its records in order") {
  fracviz::CollisionLog log;
  constexpr int records = 40'000;  // 4.5 MB at the end: the growth crosses the 2 MiB threshold
  for (int k = 1; k <= records; ++k) {
    fracviz::CollisionRecord r;
    r.id = k;
    r.beginTime = 1e-6 * k;
    log.push_back(r);
  }
  REQUIRE(log.size() == static_cast<std::size_t>(records));
  REQUIRE(log.capacity() * sizeof(fracviz::CollisionRecord) >= fracviz::largePages::size);
  for (int k = 1; k <= records; ++k) {
    INFO("record " << k);
    REQUIRE(log[static_cast<std::size_t>(k - 1)].id == k);
    REQUIRE(log[static_cast<std::size_t>(k - 1)].beginTime == 1e-6 * k);
  }
}
