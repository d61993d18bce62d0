#include "engine/FractionalLaw.hpp"
#include "engine/StateArchive.hpp"

#include <cmath>
#include <stdexcept>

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

class FractionalState final : public NormalLawState {
 public:
  FractionalState(double coefficient, double a, FractionalScheme scheme, const NormalSample& b)
      : coefficient_(coefficient), memory_(a, scheme, b) {}
  double force(const NormalSample& s, const StepSpan& span) const override {
    return coefficient_ * memory_.evaluate(s, span);  // eq31
  }
  void commit(const NormalSample& s) override { memory_.append(s); }
  void save(StateWriter& out) const override { memory_.save(out); }
  void restore(StateReader& in) override { memory_.restore(in); }

 private:
  double coefficient_;
  FractionalMemory memory_;
};
}  // namespace

FractionalLaw::FractionalLaw(double stiffness, double damping, double conversionDegree, FractionalScheme scheme)
    : FractionalLaw(stiffness, damping, ConversionDegreeRule::constant(conversionDegree), scheme) {}

FractionalLaw::FractionalLaw(double stiffness, double damping, ConversionDegreeRule rule, FractionalScheme scheme)
    : k_(stiffness), c_(damping), rule_(rule), scheme_(scheme) {
  const double a = rule_.base;
  if (!(a > -2.0 && a < 2.0)) throw std::invalid_argument("FractionalLaw: conversion degree must lie in (-2, 2)");
  if (rule_.kind != ConversionDegreeRule::Kind::Constant && !(rule_.ceiling > -2.0 && rule_.ceiling < 2.0))
    throw std::invalid_argument("FractionalLaw: the rule's ceiling must lie in (-2, 2)");
}

double FractionalLaw::coefficientFor(double a) const { return std::pow(c_, a) * std::pow(k_, 1.0 - a); }

std::unique_ptr<NormalLawState> FractionalLaw::start(const NormalSample& atBegin, const CollisionContext& context) const {
  const double a = rule_.at(context.clusterSize);
  if (a == 0.0) return std::make_unique<ElasticState>(k_);
  if (a == 1.0) return std::make_unique<ViscousState>(c_);
  return std::make_unique<FractionalState>(coefficientFor(a), a, scheme_, atBegin);
}

}  // namespace fracviz
