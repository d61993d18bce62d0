#include "engine/world/Integrator.hpp"
#include "engine/core/StateArchive.hpp"

#include <cmath>

namespace fracviz {

Integrator::Integrator(RateFunction rates) : rates_(std::move(rates)) {}

// RK4 on the columns `blocks` hands out: blocks(f) calls f(part) once per part, where part(m) is
// that part of the matrix m (the whole matrix, or one sphere's column). One formula for the whole
// system and for a list of spheres, so both give the same bits for a sphere.
template <class Blocks>
void Integrator::rungeKutta4On(const MotionState& from, double h, MotionState& to, const RateFunction& rates,
                               Blocks&& blocks) {
  const StepSpan span{from.t, from.t + h};
  rates(from, span, k1_);
  auto stageFrom = [&](const MotionRates& k, double c) {
    stage_.t = from.t + c * h;
    const double ch = c * h;
    blocks([&](auto&& part) {
      part(stage_.position) = part(from.position) + ch * part(k.velocity);
      part(stage_.velocity) = part(from.velocity) + ch * part(k.acceleration);
      part(stage_.omega) = part(from.omega) + ch * part(k.angularAcceleration);
    });
  };
  stageFrom(k1_, 0.5);
  rates(stage_, span, k2_);
  stageFrom(k2_, 0.5);
  rates(stage_, span, k3_);
  stageFrom(k3_, 1.0);
  rates(stage_, span, k4_);
  const double w = h / 6.0;
  to.t = from.t + h;
  blocks([&](auto&& part) {
    part(to.position) = part(from.position) + w * (part(k1_.velocity) + 2.0 * part(k2_.velocity) +
                                                   2.0 * part(k3_.velocity) + part(k4_.velocity));
    part(to.velocity) = part(from.velocity) + w * (part(k1_.acceleration) + 2.0 * part(k2_.acceleration) +
                                                   2.0 * part(k3_.acceleration) + part(k4_.acceleration));
    part(to.omega) = part(from.omega) + w * (part(k1_.angularAcceleration) + 2.0 * part(k2_.angularAcceleration) +
                                             2.0 * part(k3_.angularAcceleration) + part(k4_.angularAcceleration));
  });
}

void Integrator::rungeKutta4(const MotionState& from, double h, MotionState& to, const RateFunction& rates) {
  rungeKutta4On(from, h, to, rates, [](auto&& f) { f([](auto& m) -> auto& { return m; }); });
}

void Integrator::rungeKutta4(const MotionState& from, double h, MotionState& to, const RateFunction& rates,
                             const std::vector<Eigen::Index>& spheres) {
  const Eigen::Index n = from.position.cols();
  for (MotionState* s : {&stage_, &to})
    if (s->position.cols() != n) {
      s->position.resize(3, n);
      s->velocity.resize(3, n);
      s->omega.resize(3, n);
    }
  rungeKutta4On(from, h, to, rates, [&](auto&& f) {
    for (const Eigen::Index i : spheres) f([i](auto& m) { return m.col(i); });
  });
}

StepMethod Integrator::advance(const MotionState& from, double h, MotionState& to) {
  bool uniform = count_ == 4 && past(0).t == from.t;
  for (int k = 0; uniform && k < 3; ++k)
    uniform = std::abs((past(k).t - past(k + 1).t) - h) <= 1e-9 * h;
  if (!uniform) {
    rungeKutta4(from, h, to);
    return StepMethod::RungeKutta4;
  }
  const Entry &f0 = past(0), &f1 = past(1), &f2 = past(2), &f3 = past(3);
  const double w = h / 24.0;
  // Predictor: Adams-Bashforth, 4 steps.
  to.t = from.t + h;
  to.position = from.position + w * (55.0 * f0.velocity - 59.0 * f1.velocity + 37.0 * f2.velocity - 9.0 * f3.velocity);
  to.velocity = from.velocity + w * (55.0 * f0.acceleration - 59.0 * f1.acceleration + 37.0 * f2.acceleration -
                                     9.0 * f3.acceleration);
  to.omega = from.omega + w * (55.0 * f0.angularAcceleration - 59.0 * f1.angularAcceleration +
                               37.0 * f2.angularAcceleration - 9.0 * f3.angularAcceleration);
  // Evaluate at the prediction, then correct: Adams-Moulton, 3 steps (order 4).
  rates_(to, StepSpan{from.t, to.t}, k1_);
  const Eigen::Matrix3Xd predictedVelocity = to.velocity;
  to.position = from.position + w * (9.0 * predictedVelocity + 19.0 * f0.velocity - 5.0 * f1.velocity + f2.velocity);
  to.velocity = from.velocity + w * (9.0 * k1_.acceleration + 19.0 * f0.acceleration - 5.0 * f1.acceleration +
                                     f2.acceleration);
  to.omega = from.omega + w * (9.0 * k1_.angularAcceleration + 19.0 * f0.angularAcceleration -
                               5.0 * f1.angularAcceleration + f2.angularAcceleration);
  return StepMethod::AdamsBashforthMoulton4;
}

void Integrator::accept(const MotionState& state, const MotionRates& rates) {
  head_ = (head_ + 1) % 4;
  Entry& e = history_[head_];
  e.t = state.t;
  e.velocity = rates.velocity;
  e.acceleration = rates.acceleration;
  e.angularAcceleration = rates.angularAcceleration;
  count_ = std::min(count_ + 1, 4);
}

void Integrator::save(StateWriter& out) const {
  out.putInt(head_);
  out.putInt(count_);
  for (const Entry& e : history_) {
    out.putDouble(e.t);
    out.putMatrix(e.velocity);
    out.putMatrix(e.acceleration);
    out.putMatrix(e.angularAcceleration);
  }
}

void Integrator::restore(StateReader& in) {
  const auto head = in.getInt(), count = in.getInt();
  if (head < 0 || head > 3 || count < 0 || count > 4)
    throw StateArchiveError("the integrator's history position is out of range");
  head_ = static_cast<int>(head);
  count_ = static_cast<int>(count);
  for (Entry& e : history_) {
    e.t = in.getDouble();
    e.velocity = in.getMatrix();
    e.acceleration = in.getMatrix();
    e.angularAcceleration = in.getMatrix();
  }
}

}  // namespace fracviz
