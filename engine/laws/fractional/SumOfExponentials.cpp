#include "engine/laws/fractional/SumOfExponentials.hpp"

#include <Eigen/Dense>
#include <gsl/gsl_sf_gamma.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

namespace fracviz {
namespace {

// In the scaled time x = t / delta in [1, R], R = horizon / delta:
//   x^(-alpha) = 1/Gamma(alpha) int exp(-x e^u + alpha u) du  (u = ln s, over the whole line).
constexpr double step = 0.40;       // the trapezoidal rule's step in u: error ~ exp(-pi^2/step)
constexpr double topRate = 28.0;    // the largest node s = 28 (exp(-28) = 7e-13 at x >= 1)
constexpr double lowEdge = 1.0;     // nodes below s = lowEdge / R become one Gauss rule ...
constexpr Eigen::Index lowNodes = 6;  // ... of this many nodes (exp(-x s) on s < 1/R, x <= R: degree 11 suffices)
constexpr double lumpTolerance = 1e-14;  // nodes far below 1/R: one atom at s = 0, error R^(1+alpha) s^(1+alpha)

// The reduction's acceptance: its relative error, measured at this many points per unit of ln x,
// must stay below this fraction of the bound (room for the maxima between the points).
constexpr double reducedShare = 0.8;
constexpr double pointsPerUnit = 48;

std::atomic<std::uint64_t> kernelsBuilt{0};

using Real = long double;  // the reduction's linear algebra: its Gramian spans 1e-20 of its largest eigenvalue
using RealMatrix = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
using RealVector = Eigen::Matrix<Real, Eigen::Dynamic, 1>;

// sum_i weight_i exp(-rate_i t): the kernel (operator()), and the reduction's trial sums.
double exponentialSum(const std::vector<double>& rate, const std::vector<double>& weight, double t) {
  double sum = 0;
  for (std::size_t i = 0; i < rate.size(); ++i) sum += weight[i] * std::exp(-rate[i] * t);
  return sum;
}

// max |sum_i omega_i exp(-sigma_i x) x^alpha - 1| over x in [1, R], at pointsPerUnit points per unit of ln x.
double measuredError(const std::vector<double>& sigma, const std::vector<double>& omega, double alpha, double range) {
  const auto points = static_cast<int>(std::ceil(pointsPerUnit * std::log(range)));
  double worst = 0;
  for (int k = 0; k <= points; ++k) {
    const double x = std::exp(std::log(range) * k / points);
    worst = std::max(worst, std::abs(exponentialSum(sigma, omega, x) * std::pow(x, alpha) - 1.0));
  }
  return worst;
}

// Fewer exponentials for the same sum on [1, R], by balanced truncation (Moore 1981; for sums of
// exponentials, Beylkin and Monzon's reduction in spirit). The sum is the impulse response
// b^T exp(-S (x - 1)) b of the system with S = diag(sigma), b_i = sqrt(omega_i exp(-sigma_i)), on
// x - 1 in [0, R - 1]. S is symmetric and the input and output vectors are the same, so the two
// Gramians of that interval are one, G_ij = b_i b_j (1 - exp(-(sigma_i + sigma_j)(R - 1))) /
// (sigma_i + sigma_j), and its eigenvectors are the balanced coordinates: the N of the largest
// eigenvalues keep V^T S V and V^T b, whose own eigenvectors give N positive rates and weights
// again. Keeps the smallest such N (by bisection) whose measured error stays below
// reducedShare * bound, or the trapezoidal sum as it is if no smaller N does.
void reduce(std::vector<double>& sigma, std::vector<double>& omega, double alpha, double range) {
  const auto m = static_cast<Eigen::Index>(sigma.size());
  RealVector b(m), s(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    s(i) = sigma[static_cast<std::size_t>(i)];
    b(i) = std::sqrt(static_cast<Real>(omega[static_cast<std::size_t>(i)])) * std::exp(-s(i) / 2);
  }
  RealMatrix gramian(m, m);
  const Real span = static_cast<Real>(range) - 1;
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < m; ++j) {
      const Real q = s(i) + s(j);
      gramian(i, j) = b(i) * b(j) * -std::expm1(-q * span) / q;
    }
  const Eigen::SelfAdjointEigenSolver<RealMatrix> balanced(gramian);
  if (balanced.info() != Eigen::Success) return;
  // The sum kept by the n largest eigenvalues; false if a rate came out non-positive.
  auto truncated = [&](Eigen::Index n, std::vector<double>& rates, std::vector<double>& weights) {
    const RealMatrix v = balanced.eigenvectors().rightCols(n);  // ascending order: the largest last
    const Eigen::SelfAdjointEigenSolver<RealMatrix> modes(v.transpose() * s.asDiagonal() * v);
    const RealVector input = v.transpose() * b;
    rates.clear();
    weights.clear();
    if (modes.info() != Eigen::Success) return false;
    for (Eigen::Index k = 0; k < n; ++k) {
      const Real rate = modes.eigenvalues()(k), c = modes.eigenvectors().col(k).dot(input);
      if (!(rate > 0)) return false;
      rates.push_back(static_cast<double>(rate));
      weights.push_back(static_cast<double>(c * c * std::exp(rate)));  // b carried exp(-sigma / 2) twice
    }
    return true;
  };
  const double accepted = reducedShare * SumOfExponentials::bound;
  std::vector<double> rates, weights, bestRates, bestWeights;
  Eigen::Index low = 0, high = m;  // high: the smallest n known to pass (m: the trapezoidal sum itself)
  while (high - low > 1) {
    const Eigen::Index n = (low + high) / 2;
    if (truncated(n, rates, weights) && measuredError(rates, weights, alpha, range) < accepted) {
      high = n;
      bestRates.swap(rates);
      bestWeights.swap(weights);
    } else {
      low = n;
    }
  }
  if (high < m) {
    sigma.swap(bestRates);
    omega.swap(bestWeights);
  }
}

}  // namespace

SumOfExponentials::SumOfExponentials(double alpha, double delta, double horizon)
    : id_(++kernelsBuilt), alpha_(alpha), delta_(delta), horizon_(horizon) {
  if (!(alpha > 0.0 && alpha < 1.0)) throw std::invalid_argument("SumOfExponentials: alpha must lie in (0, 1)");
  if (!(delta > 0.0 && horizon > delta)) throw std::invalid_argument("SumOfExponentials: need 0 < delta < horizon");
  const double range = horizon / delta;
  const double invGamma = 1.0 / gsl_sf_gamma(alpha);
  std::vector<double> sigmas, omegas;  // in x = t / delta: s_i = sigma_i / delta, w_i = omega_i delta^-alpha
  auto add = [&](double sigma, double omega) {
    sigmas.push_back(sigma);
    omegas.push_back(omega);
  };
  // The trapezoidal rule in u, from the top down. Its nodes below lowEdge / R, and the rest of the
  // line below lumpEdge as one atom at s = 0 (a geometric series), form a discrete measure on
  // [0, lowEdge / R] on which exp(-x s) is nearly a polynomial: its Gauss rule replaces them.
  const double lumpEdge = std::log(lumpTolerance) / (1.0 + alpha) - std::log(range);
  std::vector<double> lowRate, lowWeight;
  double u = std::log(topRate);
  for (; u > lumpEdge; u -= step) {
    const double sigma = std::exp(u), omega = step * std::exp(alpha * u) * invGamma;
    if (sigma >= lowEdge / range) {
      add(sigma, omega);
    } else {
      lowRate.push_back(sigma);
      lowWeight.push_back(omega);
    }
  }
  lowRate.push_back(0.0);
  lowWeight.push_back(step * std::exp(alpha * u) * invGamma / -std::expm1(-alpha * step));

  // Gauss rule of the discrete measure (Golub-Welsch): Lanczos on diag(lowRate) from the vector of
  // sqrt(weights) gives the Jacobi matrix; its eigenvalues are the nodes, the squared first
  // components of its eigenvectors times the mass the weights. Full reorthogonalisation (6 steps).
  const auto m = static_cast<Eigen::Index>(lowRate.size());
  const Eigen::Map<const Eigen::VectorXd> nodes(lowRate.data(), m), masses(lowWeight.data(), m);
  const double mass = masses.sum();
  Eigen::MatrixXd basis(m, lowNodes);
  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(lowNodes, lowNodes);
  Eigen::VectorXd q = (masses / mass).cwiseSqrt();
  for (Eigen::Index k = 0; k < lowNodes; ++k) {
    basis.col(k) = q;
    Eigen::VectorXd r = nodes.cwiseProduct(q);
    jacobi(k, k) = q.dot(r);
    for (int pass = 0; pass < 2; ++pass) r -= basis.leftCols(k + 1) * (basis.leftCols(k + 1).transpose() * r);
    if (k + 1 < lowNodes) {
      const double beta = r.norm();
      jacobi(k, k + 1) = jacobi(k + 1, k) = beta;
      q = r / beta;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> gauss(jacobi);
  if (gauss.info() != Eigen::Success) throw std::runtime_error("SumOfExponentials: the low nodes' Gauss rule failed");
  for (Eigen::Index k = 0; k < lowNodes; ++k) {
    const double sigma = gauss.eigenvalues()[k], first = gauss.eigenvectors()(0, k);
    if (!(sigma > 0.0)) throw std::runtime_error("SumOfExponentials: a low node is not positive");
    add(sigma, mass * first * first);
  }

  reduce(sigmas, omegas, alpha, range);
  const double scale = std::pow(delta, -alpha);
  for (std::size_t i = 0; i < sigmas.size(); ++i) {
    rate_.push_back(sigmas[i] / delta);
    weight_.push_back(omegas[i] * scale);
  }
}

double SumOfExponentials::operator()(double t) const { return exponentialSum(rate_, weight_, t); }

}  // namespace fracviz
