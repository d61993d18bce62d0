#include "engine/FractionalLaw.hpp"
#include "engine/StateArchive.hpp"

#include <cmath>
#include <stdexcept>
#include <variant>

namespace fracviz {
namespace {
class ElasticState final : public NormalLawState {  // a = 0
 public:
  explicit ElasticState(double k) : k_(k) {}
  double force(const NormalSample& s, const StepSpan&) const override { return k_ * s.overlap; }
  void commit(const NormalSample&) override {}
  void save(StateWriter&) const override {}  // no history
  void restore(StateReader&) override {}

 private:
  double k_;
};

class ViscousState final : public NormalLawState {  // a = 1 (eq33, integer order)
 public:
  explicit ViscousState(double c) : c_(c) {}
  double force(const NormalSample& s, const StepSpan&) const override { return c_ * s.rate; }
  void commit(const NormalSample&) override {}
  void save(StateWriter&) const override {}  // no history
  void restore(StateReader&) override {}

 private:
  double c_;
};

// The collision's memory: the exact sums or the fast approximation, same interface.
class FractionalState final : public NormalLawState {
 public:
  using Memory = std::variant<FractionalMemory, FastFractionalMemory>;
  FractionalState(double coefficient, Memory memory) : coefficient_(coefficient), memory_(std::move(memory)) {}
  double force(const NormalSample& s, const StepSpan& span) const override {
    return coefficient_ * std::visit([&](const auto& m) { return m.evaluate(s, span); }, memory_);  // eq31
  }
  void commit(const NormalSample& s) override {
    std::visit([&](auto& m) { m.append(s); }, memory_);
  }
  void save(StateWriter& out) const override {
    std::visit([&](const auto& m) { m.save(out); }, memory_);
  }
  void restore(StateReader& in) override {
    std::visit([&](auto& m) { m.restore(in); }, memory_);
  }

 private:
  double coefficient_;
  Memory memory_;
};
}  // namespace

FractionalLaw::FractionalLaw(double stiffness, double damping, double conversionDegree, FractionalScheme scheme,
                             FractionalMemoryChoice memory)
    : FractionalLaw(stiffness, damping, ConversionDegreeRule::constant(conversionDegree), scheme, memory) {}

FractionalLaw::FractionalLaw(double stiffness, double damping, ConversionDegreeRule rule, FractionalScheme scheme,
                             FractionalMemoryChoice memory)
    : k_(stiffness), c_(damping), rule_(rule), scheme_(scheme), memory_(memory) {
  const double a = rule_.base;
  if (!(a > -2.0 && a < 2.0)) throw std::invalid_argument("FractionalLaw: conversion degree must lie in (-2, 2)");
  if (rule_.kind != ConversionDegreeRule::Kind::Constant && !(rule_.ceiling > -2.0 && rule_.ceiling < 2.0))
    throw std::invalid_argument("FractionalLaw: the rule's ceiling must lie in (-2, 2)");
  if (memory_ == FractionalMemoryChoice::Fast && !fastMemoryAllowed(a))
    throw std::invalid_argument("FractionalLaw: the fast memory needs a in (-1, 2), not within 1e-7 above -1, 0 or 1");
  if (usesFastMemory(a)) kernelFor(a);  // built once here, not at the first collision
}

bool FractionalLaw::fastMemoryAllowed(double a) { return a == 0.0 || a == 1.0 || FastFractionalMemory::available(a); }

bool FractionalLaw::usesFastMemory(double a) const {
  return memory_ != FractionalMemoryChoice::Exact && FastFractionalMemory::available(a);
}

std::shared_ptr<const SumOfExponentials> FractionalLaw::kernelFor(double a) const {
  if (!usesFastMemory(a)) return nullptr;
  const double alpha = FastFractionalMemory::kernelExponent(a);
  const std::lock_guard<std::mutex> lock(kernels_->mutex);
  auto& kernel = kernels_->byOrder[alpha];
  if (!kernel) kernel = std::make_shared<const SumOfExponentials>(alpha);
  return kernel;
}

double FractionalLaw::coefficientFor(double a) const { return std::pow(c_, a) * std::pow(k_, 1.0 - a); }

std::unique_ptr<NormalLawState> FractionalLaw::start(const NormalSample& atBegin, const CollisionContext& context) const {
  const double a = rule_.at(context.clusterSize);
  if (a == 0.0) return std::make_unique<ElasticState>(k_);
  if (a == 1.0) return std::make_unique<ViscousState>(c_);
  if (usesFastMemory(a))
    return std::make_unique<FractionalState>(
        coefficientFor(a), FractionalState::Memory(std::in_place_type<FastFractionalMemory>, a, scheme_, atBegin, kernelFor(a)));
  return std::make_unique<FractionalState>(
      coefficientFor(a), FractionalState::Memory(std::in_place_type<FractionalMemory>, a, scheme_, atBegin));
}

}  // namespace fracviz
