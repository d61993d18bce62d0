#include "engine/studies/HardSphereLine.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace fracviz {

HardSphereLine::HardSphereLine(std::vector<double> radius, std::vector<double> mass, std::vector<double> position,
                               std::vector<double> velocity, std::optional<double> wall, HardSphereLineSettings settings)
    : radius_(std::move(radius)), mass_(std::move(mass)), position_(std::move(position)),
      velocity_(std::move(velocity)), wall_(wall), settings_(settings) {
  const std::size_t n = radius_.size();
  if (mass_.size() != n || position_.size() != n || velocity_.size() != n)
    throw std::invalid_argument("HardSphereLine: radius, mass, position and velocity need one entry per sphere");
  since_.assign(n, 0.0);
  lastCollision_.assign(n, -std::numeric_limits<double>::infinity());
  stamp_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(radius_[i] > 0 && mass_[i] > 0)) throw std::invalid_argument("HardSphereLine: radius and mass must be > 0");
    if (i + 1 < n && position_[i + 1] - position_[i] < radius_[i] + radius_[i + 1] - 1e-12 * radius_[i])
      throw std::invalid_argument("HardSphereLine: spheres must be ordered along the line and not overlap");
  }
  if (wall_ && n > 0 && position_[0] - radius_[0] < *wall_ - 1e-12 * radius_[0])
    throw std::invalid_argument("HardSphereLine: the first sphere must lie above the wall");
  for (std::size_t i = 0; i < n; ++i) predict(i);
}

double HardSphereLine::position(std::size_t i) const { return positionAt(i, now_); }

double HardSphereLine::kineticEnergy() const {
  double e = 0;
  for (std::size_t i = 0; i < mass_.size(); ++i) e += 0.5 * mass_[i] * velocity_[i] * velocity_[i];
  return e;
}

void HardSphereLine::moveTo(std::size_t i, double t) {
  position_[i] = positionAt(i, t);
  since_[i] = t;
}

// Zero gaps (touching) collide at once; round-off overlaps count as touching.
void HardSphereLine::predictPair(std::size_t i) {
  const std::size_t j = i + 1;
  const double approach = velocity_[i] - velocity_[j];
  if (!(approach > 0)) return;
  const double gap = positionAt(j, now_) - positionAt(i, now_) - radius_[i] - radius_[j];
  queue_.push(Event{now_ + std::max(gap, 0.0) / approach, static_cast<int>(i), static_cast<int>(j), stamp_[i], stamp_[j]});
}

void HardSphereLine::predict(std::size_t i) {
  if (i > 0) predictPair(i - 1);
  if (i + 1 < radius_.size()) predictPair(i);
  if (i == 0 && wall_ && velocity_[0] < 0) {
    const double gap = positionAt(0, now_) - radius_[0] - *wall_;
    queue_.push(Event{now_ + std::max(gap, 0.0) / -velocity_[0], -1, 0, 0, stamp_[0]});
  }
}

bool HardSphereLine::soft(double speed, double t, int a, int b) const {
  if (speed < settings_.elasticBelow) return true;
  if (settings_.contactDuration > 0) {
    if (t - lastCollision_[static_cast<std::size_t>(b)] < settings_.contactDuration) return true;
    if (a >= 0 && t - lastCollision_[static_cast<std::size_t>(a)] < settings_.contactDuration) return true;
  }
  return false;
}

bool HardSphereLine::run(const std::function<bool()>& stop) {
  constexpr std::size_t stopCheckEvery = 4096;  // a collision costs a heap operation: the check is cheap next to a batch
  while (!queue_.empty()) {
    if (collisions_ >= settings_.maxCollisions) return false;
    if (stop && collisions_ % stopCheckEvery == 0 && stop()) return false;
    const Event ev = queue_.top();
    queue_.pop();
    const auto j = static_cast<std::size_t>(ev.second);
    if (ev.stampSecond != stamp_[j]) continue;
    if (ev.first >= 0 && ev.stampFirst != stamp_[static_cast<std::size_t>(ev.first)]) continue;
    now_ = ev.time;
    ++collisions_;
    if (ev.first < 0) {  // sphere 0 on the wall: v' = -e v
      moveTo(0, now_);
      const bool elastic = soft(-velocity_[0], now_, -1, 0);
      velocity_[0] = -(elastic ? 1.0 : settings_.wallRestitution) * velocity_[0];
      elastic_ += elastic;
      lastCollision_[0] = now_;
      ++stamp_[0];
      predict(0);
      continue;
    }
    const auto i = static_cast<std::size_t>(ev.first);
    moveTo(i, now_);
    moveTo(j, now_);
    const double approach = velocity_[i] - velocity_[j];
    const bool elastic = soft(approach, now_, ev.first, ev.second);
    const double e = elastic ? 1.0 : settings_.restitution;
    const double impulse = (1 + e) * approach * mass_[i] * mass_[j] / (mass_[i] + mass_[j]);
    velocity_[i] -= impulse / mass_[i];
    velocity_[j] += impulse / mass_[j];
    elastic_ += elastic;
    lastCollision_[i] = lastCollision_[j] = now_;
    ++stamp_[i];
    ++stamp_[j];
    predict(i);
    predict(j);
  }
  return true;
}

}  // namespace fracviz
