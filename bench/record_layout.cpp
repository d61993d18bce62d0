// Times the fixed-step fractional memory (engine/laws/fractional/FixedStepMemory.hpp) alone, advance() over R
// collisions' records per step, with the records laid out as the packing engine lays them out or
// closer: one record in use in every S slots (the engine keeps one slot per neighbour entry, and
// about half of its entries are in contact on the dense scene), optionally prefetched P records
// ahead (the engine prefetches four spheres ahead). The law is the dense scene's (bench/dense_scene.cpp:
// a = 0.3197, the L1 scheme, a step of 1e-6 s, 1000 steps). Prints one line of key=value pairs:
//   record_layout: records=R spacing=S prefetch=P steps=N exponentials=E record_bytes=B
//                  ns_per_advance=X loop_ns=X checksum=X
// loop_ns: the same loop without advance() (the overlap it feeds it), per record; ns_per_advance
// includes it. docs/performance.md ("Where the fractional law's time goes") reads these.
// Usage: fracviz_record_layout [--records R] [--spacing S] [--prefetch P] [--steps N]
#include "bench/WholeNumber.hpp"
#include "engine/laws/fractional/FastFractionalMemory.hpp"
#include "engine/laws/fractional/FixedStepMemory.hpp"
#include "engine/laws/fractional/SumOfExponentials.hpp"

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string_view>
#include <vector>

namespace {

[[noreturn]] void usage(int code) {
  std::fputs("Usage: fracviz_record_layout [--records R] [--spacing S] [--prefetch P] [--steps N]\n"
             "Times FixedStepMemory::advance() over R records (default 186000, the collisions of 64,000 spheres\n"
             "on the dense scene) for N steps (default 1000), one record in use in every S slots (default 1:\n"
             "consecutive), each prefetched P records ahead (default 0: none), and prints ns per call.\n",
             code == 0 ? stdout : stderr);
  std::exit(code);
}

// An option's whole-number value.
std::size_t sizeOption(std::string_view key, const char* text) {
  return static_cast<std::size_t>(fracviz::bench::wholeNumber("fracviz_record_layout", key, text));
}

struct alignas(64) Line {
  std::byte bytes[64];
};

// The overlap fed to record k at t: a contact closing over 2e-5 s, slightly different per record.
fracviz::NormalSample sampleAt(std::size_t k, double t) {
  const double z = 1e-6 * (1 + 0.001 * static_cast<double>(k % 17)) * -std::expm1(-t / 2e-5);
  return fracviz::NormalSample{t, z, 0.05};
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t records = 186000, spacing = 1, ahead = 0, steps = 1000;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "-h" || arg == "--help") usage(0);
    if (i + 1 >= argc) usage(2);
    if (arg == "--records") records = sizeOption(arg, argv[++i]);
    else if (arg == "--spacing") spacing = sizeOption(arg, argv[++i]);
    else if (arg == "--prefetch") ahead = sizeOption(arg, argv[++i]);
    else if (arg == "--steps") steps = sizeOption(arg, argv[++i]);
    else usage(2);
  }
  if (records == 0 || spacing == 0 || steps == 0) {
    std::fputs("fracviz_record_layout: --records, --spacing and --steps must be at least 1\n", stderr);
    return 2;
  }
  try {
    const double step = 1e-6, a = 0.3197;
    auto kernel = std::make_shared<const fracviz::SumOfExponentials>(fracviz::FastFractionalMemory::kernelExponent(a),
                                                                    fracviz::SumOfExponentials::defaultDelta,
                                                                    static_cast<double>(steps) * step);
    const fracviz::FastFractionalMemory::Constants law(a, fracviz::FractionalScheme::L1, std::move(kernel));
    const fracviz::FixedStepMemory memory(law, step);
    const std::size_t lines = memory.recordBytes() / sizeof(Line);
    std::vector<Line> storage(records * spacing * lines);
    // Record k's slot: one of the S in its group, scattered as the entries in contact are.
    auto record = [&](std::size_t k) -> fracviz::FixedStepMemory::Record& {
      const std::size_t slot = k * spacing + (k * 7919) % spacing;
      return *reinterpret_cast<fracviz::FixedStepMemory::Record*>(storage[slot * lines].bytes);
    };
    for (std::size_t k = 0; k < records; ++k) memory.begin(record(k), fracviz::NormalSample{0.3 * step, 0.0, 0.05});

    double checksum = 0;
    const auto started = std::chrono::steady_clock::now();
    for (std::size_t n = 1; n <= steps; ++n) {
      const double t = static_cast<double>(n) * step;
      const fracviz::StepSpan span{n == 1 ? 0.3 * step : t - step, t};
      for (std::size_t k = 0; k < records; ++k) {
        if (ahead > 0 && k + ahead < records) {
          const std::byte* next = reinterpret_cast<const std::byte*>(&record(k + ahead));
          for (std::size_t l = 0; l < lines; ++l) __builtin_prefetch(next + 64 * l);
        }
        checksum += memory.advance(record(k), sampleAt(k, t), span);
      }
    }
    const auto advanced = std::chrono::steady_clock::now();
    double loopChecksum = 0;
    for (std::size_t n = 1; n <= steps; ++n)
      for (std::size_t k = 0; k < records; ++k) loopChecksum += sampleAt(k, static_cast<double>(n) * step).overlap;
    const auto looped = std::chrono::steady_clock::now();

    const double calls = static_cast<double>(records) * static_cast<double>(steps);
    std::printf("record_layout: records=%zu spacing=%zu prefetch=%zu steps=%zu exponentials=%zu record_bytes=%zu "
                "ns_per_advance=%.2f loop_ns=%.2f checksum=%.10g\n",
                records, spacing, ahead, steps, memory.exponentials(), memory.recordBytes(),
                std::chrono::duration<double, std::nano>(advanced - started).count() / calls,
                std::chrono::duration<double, std::nano>(looped - advanced).count() / calls,
                checksum + 0 * loopChecksum);  // 0 * loopChecksum: that loop's result is used, so it runs
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fracviz_record_layout: %s\n", e.what());
    return 1;
  }
}
