#include "engine/SumOfExponentials.hpp"

#include <Eigen/Dense>
#include <gsl/gsl_sf_gamma.h>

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

std::atomic<std::uint64_t> kernelsBuilt{0};

}  // namespace

SumOfExponentials::SumOfExponentials(double alpha, double delta, double horizon)
    : id_(++kernelsBuilt), alpha_(alpha), delta_(delta), horizon_(horizon) {
  if (!(alpha > 0.0 && alpha < 1.0)) throw std::invalid_argument("SumOfExponentials: alpha must lie in (0, 1)");
  if (!(delta > 0.0 && horizon > delta)) throw std::invalid_argument("SumOfExponentials: need 0 < delta < horizon");
  const double range = horizon / delta;
  const double invGamma = 1.0 / gsl_sf_gamma(alpha);
  const double scale = std::pow(delta, -alpha);  // s_i = sigma_i / delta, w_i = omega_i delta^-alpha
  auto add = [&](double sigma, double omega) {
    rate_.push_back(sigma / delta);
    weight_.push_back(omega * scale);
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
}

double SumOfExponentials::operator()(double t) const {
  double sum = 0;
  for (std::size_t i = 0; i < rate_.size(); ++i) sum += weight_[i] * std::exp(-rate_[i] * t);
  return sum;
}

}  // namespace fracviz
