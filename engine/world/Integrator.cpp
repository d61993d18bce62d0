#include "engine/world/Integrator.hpp"
#include "engine/core/StateArchive.hpp"

#include <cmath>

namespace fracviz {

Integrator::Integrator(RateFunction rates) : rates_(std::move(rates)) {}

void Integrator::rungeKutta4(const MotionState& from, double h, MotionState& to, const RateFunction& rates) {
  const StepSpan span{from.t, from.t + h};
  rates(from, span, k1_);
  auto stageFrom = [&](const MotionRates& k, double c) {
    stage_.t = from.t + c * h;
    stage_.position = from.position + (c * h) * k.velocity;
    stage_.velocity = from.velocity + (c * h) * k.acceleration;
    stage_.omega = from.omega + (c * h) * k.angularAcceleration;
  };
  stageFrom(k1_, 0.5);
  rates(stage_, span, k2_);
  stageFrom(k2_, 0.5);
  rates(stage_, span, k3_);
  stageFrom(k3_, 1.0);
  rates(stage_, span, k4_);
  const double w = h / 6.0;
  to.t = from.t + h;
  to.position = from.position + w * (k1_.velocity + 2.0 * k2_.velocity + 2.0 * k3_.velocity + k4_.velocity);
  to.velocity = from.velocity + w * (k1_.acceleration + 2.0 * k2_.acceleration + 2.0 * k3_.acceleration + k4_.acceleration);
  to.omega = from.omega + w * (k1_.angularAcceleration + 2.0 * k2_.angularAcceleration +
                               2.0 * k3_.angularAcceleration + k4_.angularAcceleration);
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
  const StepSpan span{from.t, from.t + h};
  rates(from, span, k1_);
  auto stageFrom = [&](const MotionRates& k, double c) {  // as above, column by column: the same bits
    stage_.t = from.t + c * h;
    const double ch = c * h;
    for (const Eigen::Index i : spheres) {
      stage_.position.col(i) = from.position.col(i) + ch * k.velocity.col(i);
      stage_.velocity.col(i) = from.velocity.col(i) + ch * k.acceleration.col(i);
      stage_.omega.col(i) = from.omega.col(i) + ch * k.angularAcceleration.col(i);
    }
  };
  stageFrom(k1_, 0.5);
  rates(stage_, span, k2_);
  stageFrom(k2_, 0.5);
  rates(stage_, span, k3_);
  stageFrom(k3_, 1.0);
  rates(stage_, span, k4_);
  const double w = h / 6.0;
  to.t = from.t + h;
  for (const Eigen::Index i : spheres) {
    to.position.col(i) = from.position.col(i) + w * (k1_.velocity.col(i) + 2.0 * k2_.velocity.col(i) +
                                                     2.0 * k3_.velocity.col(i) + k4_.velocity.col(i));
    to.velocity.col(i) = from.velocity.col(i) + w * (k1_.acceleration.col(i) + 2.0 * k2_.acceleration.col(i) +
                                                     2.0 * k3_.acceleration.col(i) + k4_.acceleration.col(i));
    to.omega.col(i) = from.omega.col(i) + w * (k1_.angularAcceleration.col(i) + 2.0 * k2_.angularAcceleration.col(i) +
                                               2.0 * k3_.angularAcceleration.col(i) + k4_.angularAcceleration.col(i));
  }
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
