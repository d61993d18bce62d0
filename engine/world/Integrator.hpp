#pragma once
// Time integration of the equations of motion (eq21/eq22): a fourth-order Adams-Bashforth-Moulton
// predictor-corrector (PECE) on uniform steps, started and restarted by classical Runge-Kutta
// (RK4) steps. RK4 also takes the partial steps that end exactly at a located collision event,
// because a one-step method can stop anywhere. Measured order: docs/numerics.md.
#include "engine/core/Body.hpp"
#include "engine/laws/NormalLaw.hpp"

#include <array>
#include <functional>
#include <vector>

namespace fracviz {

class StateWriter;
class StateReader;

// Rates of `state` (whose time is state.t) during the step `span`.
using RateFunction = std::function<void(const MotionState& state, const StepSpan& span, MotionRates& out)>;

enum class StepMethod { RungeKutta4, AdamsBashforthMoulton4 };

class Integrator {
 public:
  explicit Integrator(RateFunction rates);

  // Advance the committed state `from` by h into `to`. ABM4 when the last three committed steps had
  // length h and nothing restarted the history since, RK4 otherwise.
  StepMethod advance(const MotionState& from, double h, MotionState& to);

  // One classical Runge-Kutta step (four rate evaluations), of the integrator's rates or of `rates`.
  void rungeKutta4(const MotionState& from, double h, MotionState& to) { rungeKutta4(from, h, to, rates_); }
  void rungeKutta4(const MotionState& from, double h, MotionState& to, const RateFunction& rates);
  // The same for the listed spheres alone, whose rates `rates` computes from their states alone:
  // their columns of `to` get the bits of the whole step, the others are left as they were.
  void rungeKutta4(const MotionState& from, double h, MotionState& to, const RateFunction& rates,
                   const std::vector<Eigen::Index>& spheres);

  // A state was committed with these rates: remember them for the multistep formulas.
  void accept(const MotionState& state, const MotionRates& rates);

  // Forget the rate history: the right-hand side changed discontinuously (a collision began or
  // ended), so the multistep formulas restart from RK4.
  void restart() { count_ = 0; }

  // Checkpoints: the rate history and its position (engine/core/StateArchive.hpp).
  void save(StateWriter& out) const;
  void restore(StateReader& in);

 private:
  struct Entry {
    double t = 0;
    Eigen::Matrix3Xd velocity, acceleration, angularAcceleration;  // rates of x, v, w
  };
  const Entry& past(int k) const { return history_[(head_ + 4 - k) % 4]; }  // k = 0: newest
  template <class Blocks>
  void rungeKutta4On(const MotionState& from, double h, MotionState& to, const RateFunction& rates, Blocks&& blocks);

  RateFunction rates_;
  std::array<Entry, 4> history_;
  int head_ = 0, count_ = 0;
  MotionRates k1_, k2_, k3_, k4_;
  MotionState stage_;
};

}  // namespace fracviz
