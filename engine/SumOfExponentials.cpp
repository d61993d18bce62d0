#include "engine/SumOfExponentials.hpp"

#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_gamma.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace fracviz {
namespace {

constexpr std::size_t jacobiNodes = 8;  // [0, 1/horizon]: exp(-t s) is within e^-1..1 there, a polynomial in s
constexpr std::size_t panelNodes = 9;   // Gauss-Legendre nodes per panel in u = ln s
constexpr double panelWidth = 2.0;      // in u = ln s
constexpr double topRate = 26.0;        // s_max delta: exp(-26) = 5e-12

using FixedWorkspace = std::unique_ptr<gsl_integration_fixed_workspace, decltype(&gsl_integration_fixed_free)>;

FixedWorkspace fixedRule(const gsl_integration_fixed_type* type, std::size_t n, double a, double b, double alpha,
                         double beta) {
  FixedWorkspace w(gsl_integration_fixed_alloc(type, n, a, b, alpha, beta), &gsl_integration_fixed_free);
  if (!w) throw std::runtime_error("SumOfExponentials: GSL could not build a quadrature rule");
  return w;
}

std::atomic<std::uint64_t> kernelsBuilt{0};

}  // namespace

SumOfExponentials::SumOfExponentials(double alpha, double delta, double horizon)
    : id_(++kernelsBuilt), alpha_(alpha), delta_(delta), horizon_(horizon) {
  if (!(alpha > 0.0 && alpha < 1.0)) throw std::invalid_argument("SumOfExponentials: alpha must lie in (0, 1)");
  if (!(delta > 0.0 && horizon > delta)) throw std::invalid_argument("SumOfExponentials: need 0 < delta < horizon");
  // Built in the scaled time x = t / delta in [1, R]; s_i = sigma_i / delta, w_i = omega_i delta^-alpha.
  const double range = horizon / delta;
  const double invGamma = 1.0 / gsl_sf_gamma(alpha);
  const double scale = std::pow(delta, -alpha);
  auto add = [&](double sigma, double omega) {
    rate_.push_back(sigma / delta);
    weight_.push_back(omega * scale);
  };
  // int_0^{1/R} exp(-x s) s^(alpha-1) ds: Gauss-Jacobi, weight (b - s)^0 (s - 0)^(alpha - 1).
  const double firstPanel = 1.0 / range;
  {
    const FixedWorkspace jacobi = fixedRule(gsl_integration_fixed_jacobi, jacobiNodes, 0.0, firstPanel, 0.0, alpha - 1.0);
    for (std::size_t i = 0; i < jacobiNodes; ++i) add(jacobi->x[i], jacobi->weights[i] * invGamma);
  }
  // int_{1/R}^{s_max} exp(-x s) s^(alpha-1) ds = int exp(-x e^u) e^(alpha u) du: Gauss-Legendre panels in u.
  const double u0 = std::log(firstPanel), u1 = std::log(topRate);
  const int panels = static_cast<int>(std::ceil((u1 - u0) / panelWidth));
  for (int j = 0; j < panels; ++j) {
    const FixedWorkspace legendre = fixedRule(gsl_integration_fixed_legendre, panelNodes, u0 + j * panelWidth,
                                              u0 + (j + 1) * panelWidth, 0.0, 0.0);
    for (std::size_t i = 0; i < panelNodes; ++i) {
      const double u = legendre->x[i];
      add(std::exp(u), legendre->weights[i] * std::exp(alpha * u) * invGamma);
    }
  }
}

double SumOfExponentials::operator()(double t) const {
  double sum = 0;
  for (std::size_t i = 0; i < rate_.size(); ++i) sum += weight_[i] * std::exp(-rate_[i] * t);
  return sum;
}

}  // namespace fracviz
