// Times the complete elliptic integrals K(k) and E(k) as the torsion-sliding law asks for them (a pair
// per sliding contact and step: engine/friction/TorsionSlidingFunctions.cpp), the engine's arithmetic-
// geometric mean (engine/friction/CompleteEllipticIntegrals.hpp) against GSL's gsl_sf_ellint_Kcomp and
// gsl_sf_ellint_Ecomp (GSL_PREC_DOUBLE), which the engine used before. M moduli, half of them
// uniform on [0, 1), half within 1e-6 of 1 (lambda near 1: a slip about as fast as the torsion), each
// pass over them R times. Prints one line of key=value pairs:
//   elliptic_integrals: moduli=M repeats=R agm_ns=X gsl_ns=X max_relative_difference_K=X _E=X
// agm_ns, gsl_ns: per pair (K and E of one modulus), the loop included. The differences are the
// largest |agm / gsl - 1| over the moduli (docs/performance.md, "Friction: the elliptic
// integrals and the held contacts").
// Usage: fracviz_elliptic_integrals [--moduli M] [--repeats R]
#include "bench/WholeNumber.hpp"
#include "engine/friction/CompleteEllipticIntegrals.hpp"

#include <gsl/gsl_mode.h>
#include <gsl/gsl_sf_ellint.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string_view>
#include <vector>

namespace {

[[noreturn]] void usage(int code) {
  std::fputs("Usage: fracviz_elliptic_integrals [--moduli M] [--repeats R]\n"
             "Times K(k) and E(k) by the engine's arithmetic-geometric mean and by GSL over M moduli (default\n"
             "65536: half uniform on [0, 1), half within 1e-6 of 1), R passes each (default 20); prints ns per\n"
             "pair and the largest relative difference of the two.\n",
             code == 0 ? stdout : stderr);
  std::exit(code);
}

std::size_t sizeOption(std::string_view key, const char* text) {
  return static_cast<std::size_t>(fracviz::bench::wholeNumber("fracviz_elliptic_integrals", key, text));
}

// ns per modulus of `pair` over every modulus, `repeats` times; the sum goes to `checksum` so that it runs.
template <class Pair>
double timed(const std::vector<double>& moduli, std::size_t repeats, double& checksum, Pair pair) {
  const auto started = std::chrono::steady_clock::now();
  for (std::size_t r = 0; r < repeats; ++r)
    for (double k : moduli) checksum += pair(k);
  const auto ended = std::chrono::steady_clock::now();
  return std::chrono::duration<double, std::nano>(ended - started).count() /
         (static_cast<double>(repeats) * static_cast<double>(moduli.size()));
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t count = 65536, repeats = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "-h" || arg == "--help") usage(0);
    if (i + 1 >= argc) usage(2);
    if (arg == "--moduli") count = sizeOption(arg, argv[++i]);
    else if (arg == "--repeats") repeats = sizeOption(arg, argv[++i]);
    else usage(2);
  }
  if (count == 0 || repeats == 0) {
    std::fputs("fracviz_elliptic_integrals: --moduli and --repeats must be at least 1\n", stderr);
    return 2;
  }
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> moduli(count);
  for (std::size_t i = 0; i < count; ++i)
    moduli[i] = i % 2 == 0 ? uniform(random) : 1 - 1e-6 * (uniform(random) + 1e-7);

  double maxK = 0, maxE = 0;
  for (double k : moduli) {
    const fracviz::CompleteEllipticIntegrals v = fracviz::completeEllipticIntegrals(k);
    maxK = std::max(maxK, std::abs(v.K / gsl_sf_ellint_Kcomp(k, GSL_PREC_DOUBLE) - 1));
    maxE = std::max(maxE, std::abs(v.E / gsl_sf_ellint_Ecomp(k, GSL_PREC_DOUBLE) - 1));
  }
  double checksum = 0;
  const double agm = timed(moduli, repeats, checksum, [](double k) {
    const fracviz::CompleteEllipticIntegrals v = fracviz::completeEllipticIntegrals(k);
    return v.K + v.E;
  });
  const double gsl = timed(moduli, repeats, checksum, [](double k) {
    return gsl_sf_ellint_Kcomp(k, GSL_PREC_DOUBLE) + gsl_sf_ellint_Ecomp(k, GSL_PREC_DOUBLE);
  });
  std::printf("elliptic_integrals: moduli=%zu repeats=%zu agm_ns=%.1f gsl_ns=%.1f max_relative_difference_K=%.2g "
              "max_relative_difference_E=%.2g checksum=%.10g\n",
              count, repeats, agm, gsl, maxK, maxE, checksum);
}
