// The normal laws at the level of one evaluation, and the discrete fractional operators (eq45,
// eq46) against closed forms of Caputo derivatives and Riemann-Liouville integrals.
#include "engine/laws/fractional/FractionalLaw.hpp"
#include "engine/laws/fractional/FractionalMemory.hpp"
#include "engine/laws/KuwabaraKonoLaw.hpp"
#include "engine/laws/LinearLaw.hpp"
#include "engine/laws/WaltonBraunLaw.hpp"

#include <catch2/catch.hpp>
#include <gsl/gsl_sf_gamma.h>

#include <cmath>
#include <functional>
#include <random>

using namespace fracviz;

namespace {
const StepSpan kPoint{};  // no step: point evaluation

// Feeds f on the grid `times` into a memory and evaluates at the last time.
double operatorOn(double a, FractionalScheme scheme, const std::vector<double>& times,
                  const std::function<double(double)>& f, const std::function<double(double)>& df) {
  FractionalMemory m(a, scheme, NormalSample{times[0], f(times[0]), df(times[0])});
  for (std::size_t l = 1; l + 1 < times.size(); ++l) m.append(NormalSample{times[l], f(times[l]), df(times[l])});
  const double t = times.back();
  return m.evaluate(NormalSample{t, f(t), df(t)}, kPoint);
}

std::vector<double> uniform(double t, int n) {
  std::vector<double> g(n + 1);
  for (int l = 0; l <= n; ++l) g[l] = t * l / n;
  return g;
}
}  // namespace

TEST_CASE("linear, Kuwabara-Kono and the integer orders of the fractional law give their formulas") {
  const NormalSample s{1e-5, 2e-6, 0.3};
  CHECK(LinearLaw(5225, 0.0981, false).begin(s)->force(s, kPoint) == Approx(5225 * 2e-6 + 0.0981 * 0.3));
  CHECK(KuwabaraKonoLaw(1392000, 33.885).begin(s)->force(s, kPoint) ==
        Approx(1392000 * std::pow(2e-6, 1.5) + 33.885 * std::sqrt(2e-6) * 0.3));
  CHECK(FractionalLaw(5000, 0.1, 0.0).begin(s)->force(s, kPoint) == Approx(5000 * 2e-6));  // a = 0: k zeta
  CHECK(FractionalLaw(5000, 0.1, 1.0).begin(s)->force(s, kPoint) == Approx(0.1 * 0.3));    // a = 1: c zeta'
  CHECK(FractionalLaw(5225, 0.297, 0.3197).coefficient() == Approx(std::pow(0.297, 0.3197) * std::pow(5225, 0.6803)));
  CHECK(LinearLaw(1, 1, true).allowsTension());
  CHECK_FALSE(LinearLaw(1, 1, false).allowsTension());
}

TEST_CASE("Walton-Braun: loading on k1, unloading on k2 from zeta0 = zeta_max (1 - k1/k2)") {
  const double k1 = 3924, k2 = 15697;
  auto state = WaltonBraunLaw(k1, k2).begin(NormalSample{});
  for (double z : {1e-6, 2e-6, 4e-6}) {
    CHECK(state->force(NormalSample{0, z, 1}, kPoint) == Approx(k1 * z));
    state->commit(NormalSample{0, z, 1});
  }
  const double zeta0 = 4e-6 * (1 - k1 / k2);
  CHECK(state->force(NormalSample{0, 3e-6, -1}, kPoint) == Approx(k2 * (3e-6 - zeta0)));
  CHECK(state->force(NormalSample{0, zeta0, -1}, kPoint) == Approx(0.0).margin(1e-12));
  state->commit(NormalSample{0, 3e-6, -1});
  // Reloading follows k2 back up to the loading line, then k1 again.
  CHECK(state->force(NormalSample{0, 3.5e-6, 1}, kPoint) == Approx(k2 * (3.5e-6 - zeta0)));
  CHECK(state->force(NormalSample{0, 5e-6, 1}, kPoint) == Approx(k1 * 5e-6));
}

TEST_CASE("Walton-Braun: a re-contact from the residual zeta0 reloads on k2 up to the earlier peak, then on k1") {
  // The first collision peaked at 4e-6 m and ended by eq25 at zeta0: the next one starts there
  // (its samples measured from zeta0) and carries on from the same plastic state.
  const double k1 = 3924, k2 = 15697, peak = 4e-6, zeta0 = peak * (1 - k1 / k2);
  auto state = WaltonBraunLaw(k1, k2).begin(NormalSample{}, CollisionContext{2, zeta0});
  CHECK(state->force(NormalSample{0, 0, 1}, kPoint) == Approx(0.0).margin(1e-15));
  CHECK(state->force(NormalSample{0, 0.5e-6, 1}, kPoint) == Approx(k2 * 0.5e-6));  // not k1 * 0.5e-6
  CHECK(state->branchIndicator(NormalSample{0, 0.5e-6, 1}) > 0);
  CHECK(state->branchIndicator(NormalSample{0, peak - zeta0, 1}) <= 0);  // the kink onto k1, located
  state->commit(NormalSample{0, peak - zeta0, 1});
  CHECK(state->force(NormalSample{0, 4e-6, 1}, kPoint) == Approx(k1 * (4e-6 + zeta0)));  // past the peak: k1
  state->commit(NormalSample{0, 4e-6, 1});
  CHECK(state->branchIndicator(NormalSample{0, 4e-6, -1e-3}) < 0);  // and it turns there
  state->commit(NormalSample{0, 4e-6, 0});
  const double newZeta0 = (4e-6 + zeta0) * (1 - k1 / k2);  // from the new peak, in the pair's overlap
  CHECK(state->force(NormalSample{0, newZeta0 - zeta0, -1}, kPoint) == Approx(0.0).margin(1e-15));
  // A pair that separated starts afresh on k1.
  auto fresh = WaltonBraunLaw(k1, k2).begin(NormalSample{}, CollisionContext{2, 0.0});
  CHECK(fresh->force(NormalSample{0, 1e-6, 1}, kPoint) == Approx(k1 * 1e-6));
}

TEST_CASE("L1 Caputo derivative (0 < a < 1) is exact for a linear overlap on any step distribution") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.2, 1.0);
  std::vector<double> times{0.0};
  for (int l = 0; l < 40; ++l) times.push_back(times.back() + 1e-6 * u(rng));  // non-uniform steps
  for (double a : {0.1, 0.3197, 0.7, 0.95}) {
    const double t = times.back();
    const double exact = 0.5 * std::pow(t, 1 - a) / gsl_sf_gamma(2 - a);  // D^a (0.5 t)
    const double got = operatorOn(a, FractionalScheme::L1, times, [](double s) { return 0.5 * s; },
                                  [](double) { return 0.5; });
    CHECK(got == Approx(exact).epsilon(1e-12));
    // eq45 as written (A_l = zeta'(t_l)) is exact here too, since zeta' is constant.
    CHECK(operatorOn(a, FractionalScheme::Paper, times, [](double s) { return 0.5 * s; }, [](double) { return 0.5; }) ==
          Approx(exact).epsilon(1e-12));
  }
}

TEST_CASE("discrete operators converge to the closed forms at their orders on a quadratic overlap") {
  // D^a t^2 = 2 t^(2-a) / Gamma(3-a);  I^b t^2 = 2 t^(2+b) / Gamma(3+b).
  auto f = [](double s) { return s * s; };
  auto df = [](double s) { return 2 * s; };
  struct Case { double a; FractionalScheme scheme; double order; };
  for (const Case& c : {Case{0.3197, FractionalScheme::L1, 2 - 0.3197}, Case{0.7, FractionalScheme::L1, 2 - 0.7},
                        Case{0.3197, FractionalScheme::Paper, 1.0}, Case{-0.2, FractionalScheme::L1, 2.0},
                        Case{-0.2, FractionalScheme::Paper, 1.0}}) {
    const double t = 1.0;
    const double exact = 2 * std::pow(t, 2 - c.a) / gsl_sf_gamma(3 - c.a);  // both forms, b = -a
    const double e1 = std::abs(operatorOn(c.a, c.scheme, uniform(t, 100), f, df) - exact);
    const double e2 = std::abs(operatorOn(c.a, c.scheme, uniform(t, 200), f, df) - exact);
    const double observed = std::log2(e1 / e2);
    INFO("a = " << c.a << ", scheme " << (c.scheme == FractionalScheme::L1 ? "l1" : "paper")
                << ": error " << e1 << " -> " << e2 << ", observed order " << observed);
    CHECK(e1 < 1e-2 * exact);
    CHECK(observed == Approx(c.order).margin(0.1));
    WARN("operator order: a = " << c.a << (c.scheme == FractionalScheme::L1 ? " l1" : " paper") << " observed " << observed);
  }
}

TEST_CASE("1 < a < 2: eq32's initial term is exact for a linear overlap and integrated over a step") {
  const double a = 1.3, rate = 0.5;
  FractionalMemory m(a, FractionalScheme::L1, NormalSample{0, 0, rate});
  // Point value at t: D^a (rate t) = rate t^(1-a) / Gamma(2-a) (Riemann-Liouville = Caputo + initial term).
  const double t = 3e-6;
  CHECK(m.evaluate(NormalSample{t, rate * t, rate}, kPoint) == Approx(rate * std::pow(t, 1 - a) / gsl_sf_gamma(2 - a)));
  // Over the first step [0, h] the singular term is replaced by its mean: h * mean = exact impulse.
  const double h = 2e-6;
  const double mean = m.evaluate(NormalSample{h, rate * h, rate}, StepSpan{0, h});
  CHECK(std::isfinite(m.evaluate(NormalSample{0, 0, rate}, StepSpan{0, h})));
  CHECK(mean * h == Approx(rate * std::pow(h, 2 - a) / gsl_sf_gamma(3 - a)).epsilon(1e-12));
}

TEST_CASE("the fractional law rejects a conversion degree outside (-2, 2)") {
  CHECK_THROWS_AS(FractionalLaw(1, 1, 2.0), std::invalid_argument);
  CHECK_THROWS_AS(FractionalLaw(1, 1, -2.5), std::invalid_argument);
  CHECK_NOTHROW(FractionalLaw(1, 1, 1.9));
}

TEST_CASE("the conversion-degree rule: both readings of a'(nc) ~ 1 + exp(-nc) give a(2) = base") {
  const double base = 0.03;
  ConversionDegreeRule scale{ConversionDegreeRule::Kind::Scale, base, 0, 0.95};
  ConversionDegreeRule derivative{ConversionDegreeRule::Kind::Derivative, base, base, 0.95};
  CHECK(ConversionDegreeRule::constant(base).at(17) == base);
  CHECK(scale.at(2) == Approx(base));
  CHECK(scale.at(3) == Approx(base * (1 + std::exp(-3.0)) / (1 + std::exp(-2.0))));
  CHECK(scale.at(1000) == Approx(base / (1 + std::exp(-2.0))));
  CHECK(derivative.at(2) == Approx(base));
  CHECK(derivative.at(3) == Approx(base + base * (1 + std::exp(-2.0) - std::exp(-3.0))));
  CHECK(derivative.at(1000) == 0.95);  // capped
  // The law picks a per collision from its cluster: K = c^a k^(1-a) with that a.
  const FractionalLaw law(5000, 0.1, derivative);
  const NormalSample s{1e-6, 0.5e-6, 0.5};
  auto pair = law.begin(NormalSample{0, 0, 0.5}, CollisionContext{2});
  auto cluster = law.begin(NormalSample{0, 0, 0.5}, CollisionContext{5});
  const double a5 = derivative.at(5);
  CHECK(pair->force(s, StepSpan{}) == Approx(law.coefficientFor(base) * 0.5 * std::pow(1e-6, 1 - base) / gsl_sf_gamma(2 - base)));
  CHECK(cluster->force(s, StepSpan{}) == Approx(law.coefficientFor(a5) * 0.5 * std::pow(1e-6, 1 - a5) / gsl_sf_gamma(2 - a5)));
}
