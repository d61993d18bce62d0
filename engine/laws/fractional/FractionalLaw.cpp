#include "engine/laws/fractional/FractionalLaw.hpp"
#include "engine/core/StateArchive.hpp"
#include "engine/laws/fractional/FixedStepMemory.hpp"
#include "engine/laws/MemorylessState.hpp"

#include <numbers>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace fracviz {
namespace {
// The collision's memory: the exact sums (FractionalMemory) or the fast approximation
// (FastFractionalMemory), same interface.
template <class Memory>
class FractionalState final : public NormalLawState {
 public:
  template <class... Args>
  FractionalState(double coefficient, Args&&... args) : coefficient_(coefficient), memory_(std::forward<Args>(args)...) {
    if constexpr (std::is_same_v<Memory, FastFractionalMemory>)
      hotBytes_ = static_cast<std::size_t>(static_cast<const char*>(memory_.hotEnd()) - reinterpret_cast<const char*>(this));
  }
  double force(const NormalSample& s, const StepSpan& span) const override { return coefficient_ * memory_.evaluate(s, span); }  // eq31
  void commit(const NormalSample& s) override { memory_.append(s); }
  void save(StateWriter& out) const override { memory_.save(out); }
  void restore(StateReader& in) override { memory_.restore(in); }

 private:
  double coefficient_;
  Memory memory_;
};
}  // namespace

FractionalLaw::FractionalLaw(double stiffness, double damping, double conversionDegree, FractionalScheme scheme,
                             FractionalMemoryChoice memory, double horizon)
    : FractionalLaw(stiffness, damping, ConversionDegreeRule::constant(conversionDegree), scheme, memory, horizon) {}

FractionalLaw::FractionalLaw(double stiffness, double damping, ConversionDegreeRule rule, FractionalScheme scheme,
                             FractionalMemoryChoice memory, double horizon)
    : k_(stiffness), c_(damping), rule_(rule), scheme_(scheme), memory_(memory),
      horizon_(std::clamp(horizon, 10 * SumOfExponentials::defaultDelta, longestHorizon)) {
  if (!(horizon > 0)) throw std::invalid_argument("FractionalLaw: the horizon must be positive");
  const double a = rule_.base;
  if (!(a > -2.0 && a < 2.0)) throw std::invalid_argument("FractionalLaw: conversion degree must lie in (-2, 2)");
  if (rule_.kind != ConversionDegreeRule::Kind::Constant && !(rule_.ceiling > -2.0 && rule_.ceiling < 2.0))
    throw std::invalid_argument("FractionalLaw: the rule's ceiling must lie in (-2, 2)");
  if (memory_ == FractionalMemoryChoice::Fast && !fastMemoryAllowed(a))
    throw std::invalid_argument("FractionalLaw: the fast memory needs a in (-1, 2), not within 1e-7 above -1, 0 or 1");
  baseConstants_ = constantsFor(a);  // built here, not at the first collision
}

bool FractionalLaw::fastMemoryAllowed(double a) { return a == 0.0 || a == 1.0 || FastFractionalMemory::available(a); }

bool FractionalLaw::usesFastMemory(double a) const {
  return memory_ != FractionalMemoryChoice::Exact && FastFractionalMemory::available(a);
}

std::shared_ptr<const SumOfExponentials> FractionalLaw::kernelFor(double a) const {
  const auto constants = constantsFor(a);
  return constants ? constants->kernel : nullptr;
}

std::shared_ptr<const FastFractionalMemory::Constants> FractionalLaw::constantsFor(double a) const {
  if (!usesFastMemory(a)) return nullptr;
  if (a == rule_.base && baseConstants_) return baseConstants_;  // no lock: the common case
  const double alpha = FastFractionalMemory::kernelExponent(a);
  const std::lock_guard<std::mutex> lock(kernels_->mutex);
  auto& constants = kernels_->byDegree[a];
  if (!constants) {
    auto& kernel = kernels_->byExponent[alpha];  // shared by the a with the same alpha as computed
    if (!kernel) kernel = std::make_shared<const SumOfExponentials>(alpha, SumOfExponentials::defaultDelta, horizon_);
    constants = std::make_shared<const FastFractionalMemory::Constants>(a, scheme_, kernel);
  }
  return constants;
}

double FractionalLaw::coefficientFor(double a) const { return std::pow(c_, a) * std::pow(k_, 1.0 - a); }

std::unique_ptr<NormalLawState> FractionalLaw::start(const NormalSample& atBegin, const CollisionContext& context) const {
  const double a = rule_.at(context.clusterSize);
  if (a == 0.0) return memorylessState([k = k_](const NormalSample& s) { return k * s.overlap; });
  if (a == 1.0) return memorylessState([c = c_](const NormalSample& s) { return c * s.rate; });  // eq33, integer order
  if (usesFastMemory(a))
    return std::make_unique<FractionalState<FastFractionalMemory>>(coefficientFor(a), constantsFor(a), atBegin);
  return std::make_unique<FractionalState<FractionalMemory>>(coefficientFor(a), a, scheme_, atBegin);
}

std::optional<FixedStepForm> FractionalLaw::fixedStepForm(double step) const {
  const double a = rule_.at(2);  // a binary collision
  const auto constants = constantsFor(a);
  if (!constants || !FixedStepMemory::fits(*constants, step)) return std::nullopt;
  return FixedStepForm{std::make_shared<const FixedStepMemory>(*constants, step), coefficientFor(a)};
}

namespace {
// The damping c that gives the fractional law the time scale T: m / K = T^(2-a), K = c^a k^(1-a) (eq31).
double dampingForScale(double m, double k, double a, double timeScale) {
  const double K = m / std::pow(timeScale, 2 - a);
  return std::pow(K / std::pow(k, 1 - a), 1 / a);
}

std::shared_ptr<const NormalLaw> fractionalWithScale(double m, double k, double a, double timeScale) {
  return std::make_shared<FractionalLaw>(k, dampingForScale(m, k, a, timeScale), a);
}

LawFit fractionalFor(const CalibrationTarget& t, const HeadOnTrial& trial, double k, double a) {
  // t_c is proportional to T = (m/K)^(1/(2-a)): one simulation gives the ratio.
  const double T0 = t.collisionalTime / std::numbers::pi;
  const double tc0 = trial(fractionalWithScale(t.effectiveMass, k, a, T0)).collisionalTime;
  const double c = dampingForScale(t.effectiveMass, k, a, T0 * t.collisionalTime / tc0);
  return LawFit{"fractional", std::make_shared<FractionalLaw>(k, c, a),
                {{"k", k, "kg/s^2"}, {"c", c, "kg/s"}, {"a", a, "1"}}};
}
}  // namespace

LawFit fitFractional(const CalibrationTarget& t, const HeadOnTrial& trial, double k) {
  validateTarget(t);
  if (!(k > 0)) throw CalibrationError("fractional stiffness k: must be > 0, got " + calibrationNumber(k));
  const double T0 = t.collisionalTime / std::numbers::pi;
  const double a = solveRestitution(
      [&](double degree) { return trial(fractionalWithScale(t.effectiveMass, k, degree, T0)).restitution; },
      t.restitution, 1e-3, 0.95, "fractional", "the conversion degree a");
  return fractionalFor(t, trial, k, a);
}

LawFit fitFractionalDamping(const CalibrationTarget& t, const HeadOnTrial& trial, double k, double a) {
  validateTarget(t);
  if (!(k > 0)) throw CalibrationError("fractional stiffness k: must be > 0, got " + calibrationNumber(k));
  if (!(a > 0 && a < 1)) throw CalibrationError("conversion degree a: must be in (0, 1), got " + calibrationNumber(a));
  return fractionalFor(t, trial, k, a);
}

}  // namespace fracviz
