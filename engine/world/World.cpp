#include "engine/world/World.hpp"

#include "engine/contact/CollisionOutcome.hpp"
#include "engine/contact/ContactLifecycle.hpp"
#include "engine/friction/RollingConstraint.hpp"
#include "engine/events/EventLocator.hpp"
#include "engine/core/MotionTotals.hpp"
#include "engine/contact/EngineArchive.hpp"
#include "engine/core/StateArchive.hpp"
#include "engine/contact/IdOrderRelease.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace fracviz {

namespace {
// The bodies each body collides with now, as compressed rows: body b's partners are
// partner[first[b]] .. partner[first[b + 1] - 1]. Spheres are 0 .. n-1 and walls n + w; without
// `throughWalls` the sphere-wall collisions are left out (a wall then joins no spheres).
struct CollisionGraph {
  std::vector<std::size_t> first, partner;
  CollisionGraph(const std::vector<ActiveCollision>& active, std::size_t spheres, std::size_t walls, bool throughWalls)
      : first(spheres + walls + 1, 0) {
    auto other = [&](const ActiveCollision& c) {
      return c.record.withWall ? spheres + static_cast<std::size_t>(c.j) : static_cast<std::size_t>(c.j);
    };
    for (const ActiveCollision& c : active)
      if (throughWalls || !c.record.withWall) {
        ++first[static_cast<std::size_t>(c.i) + 1];
        ++first[other(c) + 1];
      }
    for (std::size_t b = 0; b + 1 < first.size(); ++b) first[b + 1] += first[b];
    partner.resize(first.back());
    std::vector<std::size_t> fill(first.begin(), first.end() - 1);
    for (const ActiveCollision& c : active)
      if (throughWalls || !c.record.withWall) {
        const std::size_t a = static_cast<std::size_t>(c.i), b = other(c);
        partner[fill[a]++] = b;
        partner[fill[b]++] = a;
      }
  }
  // Breadth first from `seeds`, at most `levels` collisions out (every connected body for
  // levels < 0): the bodies reached, each once, in the order reached, and their marks.
  std::vector<std::size_t> reach(const std::vector<std::size_t>& seeds, int levels, std::vector<char>& reached) const {
    reached.assign(first.size() - 1, 0);
    std::vector<std::size_t> order;
    auto add = [&](std::size_t b) {
      if (!reached[b]) {
        reached[b] = 1;
        order.push_back(b);
      }
    };
    for (const std::size_t b : seeds) add(b);
    for (std::size_t begin = 0, level = 0; begin < order.size() && (levels < 0 || level < static_cast<std::size_t>(levels));
         ++level) {
      const std::size_t end = order.size();
      for (std::size_t k = begin; k < end; ++k)
        for (std::size_t e = first[order[k]]; e < first[order[k] + 1]; ++e) add(partner[e]);
      begin = end;
    }
    return order;
  }
};
}  // namespace

struct World::Candidate {
  // The order breaks ties: eq24 before eq25; a law's branch switch (kink) before a begin.
  // Stick: a sliding contact's slip falls into eq47's ramp or reverses; it rolls from there (eq28).
  // Slide: a rolling or static contact's constraint needs more than mu_s N; it slides from there.
  enum Kind { EndOverlap = 0, EndForce = 1, Kink = 2, Stick = 3, Slide = 4, Begin = 5 };
  Kind kind = Begin;
  int collisionId = 0;  // for ends
  int i = 0, j = 0;     // for begins
  bool wall = false;
  double reference = 0;
  Vec3 direction = Vec3::Zero();  // Stick: the slip direction at the step's start
  double tau = 0;
};

World::World(std::vector<Sphere> spheres, std::vector<Wall> walls, MotionState initial, Interactions laws,
             WorldSettings settings)
    : spheres_(std::move(spheres)), walls_(std::move(walls)), laws_(std::move(laws)), settings_(settings),
      state_(std::move(initial)),
      integrator_([this](const MotionState& s, const StepSpan& span, MotionRates& out) { evaluate(s, span, out); }) {
  const auto n = static_cast<Eigen::Index>(spheres_.size());
  if (state_.position.cols() != n || state_.velocity.cols() != n || state_.omega.cols() != n)
    throw std::invalid_argument("World: the initial state must have one column per sphere");
  if (!laws_.spheres || !laws_.walls) throw std::invalid_argument("World: both normal laws must be set");
  if (!(settings_.timeStep > 0)) throw std::invalid_argument("World: the time step must be > 0");
  for (const Sphere& s : spheres_) radius_.push_back(s.radius);
  if (!radius_.empty()) touching_ = TouchingPairs(0.2 * *std::min_element(radius_.begin(), radius_.end()));
  startTime_ = state_.t;

  // Bodies touching at t = 0 (overlap within the tolerance times the smaller radius of the two)
  // start from that overlap; deeper overlaps are errors.
  auto admit = [&](const Key& key, double overlap, const std::string& what) {
    const double smaller = key.wall ? radius_[key.i] : std::min(radius_[key.i], radius_[key.j]);
    if (const double start = admitTouching(overlap, smaller, settings_.touchTolerance, state_.t, [&] { return what; });
        start > 0)
      residual_[key] = start;
  };
  touching_.find(state_.position, radius_, pairs_);
  for (auto [i, j] : pairs_)
    admit(Key{i, j, false}, geometryOf(state_, i, j, false).overlap,
          "spheres " + std::to_string(spheres_[i].id) + " and " + std::to_string(spheres_[j].id));
  for (int i = 0; i < static_cast<int>(n); ++i)
    for (int w = 0; w < static_cast<int>(walls_.size()); ++w)
      admit(Key{i, w, true}, geometryOf(state_, i, w, true).overlap,
            "sphere " + std::to_string(spheres_[i].id) + " and wall " + std::to_string(walls_[w].id));

  refreshCommitted(StepSpan{state_.t, state_.t});
  integrator_.accept(state_, rates_);
}

ContactGeometry World::geometryOf(const MotionState& s, int i, int j, bool wall) const {
  return wall ? sphereWall(s.position.col(i), radius_[i], walls_[j])
              : sphereSphere(s.position.col(i), radius_[i], s.position.col(j), radius_[j]);
}

double World::normalVelocityOf(const MotionState& s, const ContactGeometry& g, int i, int j, bool wall) const {
  const Vec3 vj = wall ? Vec3::Zero() : Vec3(s.velocity.col(j));
  return (Vec3(s.velocity.col(i)) - vj).dot(g.normal);  // u_zeta^lin = d overlap / dt
}

NormalSample World::sampleOf(const MotionState& s, const ActiveCollision& c, ContactGeometry& g) const {
  g = geometryOf(s, c.i, c.j, c.record.withWall);
  return NormalSample{s.t, g.overlap - c.record.referenceOverlap, normalVelocityOf(s, g, c.i, c.j, c.record.withWall)};
}

void World::evaluate(const MotionState& s, const StepSpan& span, MotionRates& out,
                     std::vector<ContactLoad>* loads, const std::vector<std::size_t>* only,
                     const std::vector<Eigen::Index>* spheres) const {
  ++evaluations_;
  const auto count = s.position.cols();
  if (spheres) {
    if (out.velocity.cols() != count) {
      out.velocity.resize(3, count);
      out.acceleration.resize(3, count);
      out.angularAcceleration.resize(3, count);
    }
    for (const Eigen::Index i : *spheres) {
      out.velocity.col(i) = s.velocity.col(i);
      out.acceleration.col(i) = settings_.gravity;
      out.angularAcceleration.col(i).setZero();
    }
  } else {
    out.velocity = s.velocity;
    out.acceleration = settings_.gravity.replicate(1, count);
    out.angularAcceleration.setZero(3, count);
  }
  if (loads) loads->assign(active_.size(), ContactLoad{});
  auto apply = [&](const ActiveCollision& c, const Vec3& force, const Vec3& torqueI, const Vec3& torqueJ) {
    out.acceleration.col(c.i) += force / spheres_[c.i].mass;
    out.angularAcceleration.col(c.i) += torqueI / spheres_[c.i].inertia;
    if (!c.record.withWall) {
      out.acceleration.col(c.j) -= force / spheres_[c.j].mass;
      out.angularAcceleration.col(c.j) += torqueJ / spheres_[c.j].inertia;
    }
  };
  struct Constraint {
    std::size_t index;
    ContactGeometry g;
    Vec3 slip;
    double normalForce;
  };
  std::vector<Constraint> constraints;
  std::vector<int> heldContacts;  // per sphere, once there is a held contact
  const std::size_t listed = only ? only->size() : active_.size();
  for (std::size_t n = 0; n < listed; ++n) {
    const std::size_t k = only ? (*only)[n] : n;
    const ActiveCollision& c = active_[k];
    ContactGeometry g;
    const NormalSample sample = sampleOf(s, c, g);
    const double raw = c.law->force(sample, span);
    const double R = appliedForce(c.lawType->allowsTension(), sample.overlap, raw);
    const Vec3 force = -R * g.normal;  // on i; the normal points from i to j (eq30: -R_zeta)
    apply(c, force, g.branchI.cross(force), g.branchJ.cross(-force));
    if (loads) {
      ContactLoad& load = (*loads)[k];
      load.geometry = g;
      load.rate = sample.rate;
      load.raw = raw;
      load.normal = R;
    }
    if (c.friction == FrictionState::None || R <= 0) continue;

    const bool wall = c.record.withWall;
    const Vec3 wi = s.omega.col(c.i), wj = wall ? Vec3::Zero() : Vec3(s.omega.col(c.j));
    const Vec3 vj = wall ? Vec3::Zero() : Vec3(s.velocity.col(c.j));
    const TangentialKinematics kin = tangentialKinematics(g, relativeVelocity(g, s.velocity.col(c.i), wi, vj, wj), wi, wj);
    const FrictionParameters& p = *c.frictionLaw;
    const RotationalStop stop = rotationalStopOf(c);
    const ContactFrame frame = c.frame.transported(g.normal);
    const Vec3 resistance = rollingResistance(p, g, frame, kin, R, stop);
    if (c.friction == FrictionState::Sliding) {
      const TangentialLoad load = torsionSliding(p, g, frame, kin, R);
      apply(c, load.force, load.torqueI + resistance, load.torqueJ - resistance);
      if (loads) (*loads)[k].force = load.force;
      continue;
    }
    {  // rolling and static: eq40's torsion, neither it nor the resistance beyond what stops the rotation;
       // the tangential force as at the last committed point until all are corrected below
      const Vec3 torque = heldTorsionTorque(p, g, kin, R, stop) + resistance;
      apply(c, c.tangentialForce, g.branchI.cross(c.tangentialForce) + torque,
            g.branchJ.cross(-c.tangentialForce) - torque);
    }
    constraints.push_back(Constraint{k, g, kin.slip, R});
    if (heldContacts.empty()) heldContacts.assign(static_cast<std::size_t>(count), 0);
    ++heldContacts[static_cast<std::size_t>(c.i)];
    if (!wall) ++heldContacts[static_cast<std::size_t>(c.j)];
  }
  // Rolling and static contacts (eq37, eq371), all from the same accelerations, then applied
  // together; beyond mu_s N the contact slides (updateFrictionStates).
  auto response = [&](int b) {
    return BodyResponse{out.acceleration.col(b), out.angularAcceleration.col(b), spheres_[b].mass, spheres_[b].inertia,
                        heldContacts[static_cast<std::size_t>(b)]};
  };
  std::vector<HeldTangential> held(constraints.size());
  for (std::size_t h = 0; h < constraints.size(); ++h) {
    const Constraint& k = constraints[h];
    const ActiveCollision& c = active_[k.index];
    const BodyResponse bi = response(c.i);
    const BodyResponse bj = c.record.withWall ? BodyResponse{} : response(c.j);
    held[h] = holdRolling(k.g, bi, c.record.withWall ? nullptr : &bj, k.slip, c.tangentialForce, settings_.timeStep,
                          c.frictionLaw->staticCoefficient * k.normalForce);
  }
  for (std::size_t h = 0; h < constraints.size(); ++h) {
    const Constraint& k = constraints[h];
    const ActiveCollision& c = active_[k.index];
    const Vec3 change = held[h].force - c.tangentialForce;
    apply(c, change, k.g.branchI.cross(change), k.g.branchJ.cross(-change));
    if (loads) {
      (*loads)[k.index].force = held[h].force;
      (*loads)[k.index].required = held[h].required;
    }
  }
}

RotationalStop World::rotationalStopOf(const ActiveCollision& c) const {
  return rotationalStop(spheres_[c.i].inertia, c.record.withWall ? 0.0 : spheres_[c.j].inertia, settings_.timeStep);
}

// Friction state changes at a committed point (eq28, eq38). Sliding -> rolling and rolling -> sliding
// are located inside the step as events (Stick, Slide); here what remains: a slip already inside
// eq47's ramp rolls, a constraint above mu_s N slides, and rolling <-> static when the torsion and
// rolling resistance come to hold the relative rotation or no longer do.
bool World::updateFrictionStates() {
  bool changed = false;
  for (ActiveCollision& c : active_) {
    if (c.friction == FrictionState::None) continue;
    const FrictionParameters& p = *c.frictionLaw;
    if (c.friction == FrictionState::Sliding) {  // slip inside eq47's ramp: it rolls
      if (slipOf(state_, c).norm() <= p.eps2) {
        c.friction = FrictionState::Rolling;
        changed = true;
      }
      continue;
    }
    const bool wall = c.record.withWall;
    const Vec3 w = Vec3(state_.omega.col(c.i)) - (wall ? Vec3::Zero() : Vec3(state_.omega.col(c.j)));
    const double normal = std::max(0.0, c.force);
    const double required = c.force > 0 ? c.requiredTangential : 0.0;
    const FrictionState next = heldFrictionState(required, p.staticCoefficient * normal,
                                                 rotationHeld(p, c.geometry, w, normal, rotationalStopOf(c)));
    changed = changed || next == FrictionState::Sliding;  // the tangential force jumps
    c.friction = next;
  }
  return changed;
}

Vec3 World::slipOf(const MotionState& s, const ActiveCollision& c) const {
  const bool wall = c.record.withWall;
  const ContactGeometry g = geometryOf(s, c.i, c.j, wall);
  const Vec3 wj = wall ? Vec3::Zero() : Vec3(s.omega.col(c.j));
  const Vec3 vj = wall ? Vec3::Zero() : Vec3(s.velocity.col(c.j));
  const Vec3 u = relativeVelocity(g, s.velocity.col(c.i), s.omega.col(c.i), vj, wj).total;
  return u - u.dot(g.normal) * g.normal;
}

// The rates at the committed state, and each collision's values there, from one evaluation.
void World::refreshCommitted(const StepSpan& span) {
  evaluate(state_, span, rates_, &loads_);
  for (std::size_t k = 0; k < active_.size(); ++k) {
    ActiveCollision& c = active_[k];
    const ContactLoad& load = loads_[k];
    c.geometry = load.geometry;
    c.normalVelocity = load.rate;
    c.previousRawForce = c.rawForce;
    c.rawForce = load.raw;
    c.force = load.normal;
    c.tangentialForce = load.force;
    c.requiredTangential = load.required;
    trackPeaks(c.record.peakForce, c.record.minForce, c.record.peakOverlap, c.force, c.rawForce, c.geometry.overlap);
    const bool wall = c.record.withWall;
    const double smaller = wall ? radius_[c.i] : std::min(radius_[c.i], radius_[c.j]);
    if (c.record.peakOverlap > smaller && !c.record.beyondRadius) [[unlikely]] {
      c.record.beyondRadius = true;
      const int smallest = wall || radius_[c.i] <= radius_[c.j] ? c.i : c.j;
      beyondRadius_.push_back(OverlapBeyondRadius{c.record.first, c.record.second, wall, state_.t, c.geometry.overlap,
                                                  smaller, spheres_[smallest].id});
    }
  }
}

std::vector<OverlapBeyondRadius> World::takeOverlapsBeyondRadius() { return std::exchange(beyondRadius_, {}); }

std::string World::nonFiniteReport(const MotionState& s) const {
  std::ostringstream msg;
  msg.precision(17);
  msg << "the state became non-finite between t = " << state_.t << " and t = " << s.t << " s";
  for (Eigen::Index i = 0; i < s.position.cols(); ++i) {
    const bool position = s.position.col(i).allFinite(), velocity = s.velocity.col(i).allFinite(),
               omega = s.omega.col(i).allFinite();
    if (position && velocity && omega) continue;
    const Sphere& sphere = spheres_[static_cast<std::size_t>(i)];
    std::string what;
    for (const auto& [ok, name] : {std::pair{position, "position"}, std::pair{velocity, "velocity"},
                                   std::pair{omega, "angular velocity"}})
      if (!ok) what += (what.empty() ? "" : ", ") + std::string(name);
    msg << ": particle " << sphere.id << " (" << what << ")";
    bool first = true;
    for (const ActiveCollision& c : active_) {
      if (c.i != i && (c.record.withWall || c.j != i)) continue;
      msg << (first ? ", in collision " : ", ") << c.record.id << " (" << c.record.first
          << (c.record.withWall ? "-w" : "-") << c.record.second << ", begun at t = " << c.record.beginTime
          << " s, overlap " << c.geometry.overlap << " m, normal force " << c.force << " N)";
      first = false;
    }
    if (first) msg << ", in no collision";
    break;  // the first such particle: the one to look at
  }
  return msg.str();
}

void World::commit(const MotionState& s, const StepSpan& span) {
  if (!s.position.allFinite() || !s.velocity.allFinite() || !s.omega.allFinite())
    throw std::runtime_error(nonFiniteReport(s));
  state_ = s;
  for (ActiveCollision& c : active_) {
    ContactGeometry g;
    c.law->commit(sampleOf(state_, c, g));
    c.frame = c.frame.transported(g.normal);
  }
  refreshCommitted(span);
  if (updateFrictionStates()) {  // the tangential forces jump: restart the multistep history here
    integrator_.restart();
    refreshCommitted(StepSpan{state_.t, state_.t});
  }
  integrator_.accept(state_, rates_);
  forgetSeparated();
}

void World::forgetSeparated() {
  for (auto it = residual_.begin(); it != residual_.end();) {
    if (geometryOf(state_, it->first.i, it->first.j, it->first.wall).overlap <= 0)
      it = residual_.erase(it);
    else
      ++it;
  }
}

void World::notify(CommitKind kind) {
  if (observer_) observer_(*this, kind);
}

std::vector<World::Candidate> World::detect(const MotionState& from, const MotionState& to) {
  std::vector<Candidate> found;
  std::vector<Key> busy;  // the pairs in a collision, sorted below
  busy.reserve(active_.size());
  const StepSpan span{from.t, to.t};
  for (const ActiveCollision& c : active_) {
    busy.push_back(Key{c.i, c.j, c.record.withWall});
    ContactGeometry g;
    const NormalSample sample = sampleOf(to, c, g);
    Candidate cand;
    cand.collisionId = c.record.id;
    if (sample.overlap <= 0) {  // eq24
      cand.kind = Candidate::EndOverlap;
      found.push_back(cand);
    }
    if (!c.lawType->allowsTension() && c.law->force(sample, span) <= 0) {  // eq25
      cand.kind = Candidate::EndForce;
      found.push_back(cand);
    }
    // A branch switch is a sign change inside the step: a collision that begins on the boundary
    // (zero rate, touching bodies) has not switched.
    if (c.law->branchIndicator(sample) <= 0) {
      ContactGeometry atStart;
      if (c.law->branchIndicator(sampleOf(from, c, atStart)) > 0) {
        cand.kind = Candidate::Kink;
        found.push_back(cand);
      }
    }
  }
  for (const ActiveCollision& c : active_) {
    if (c.friction != FrictionState::Sliding) continue;
    // The slip enters eq47's ramp (|slip| <= eps2, where the force starts to fade) or reverses.
    const Vec3 before = slipOf(from, c), after = slipOf(to, c);
    if (before.norm() > c.frictionLaw->eps2 && (after.norm() <= c.frictionLaw->eps2 || after.dot(before) <= 0)) {
      Candidate cand;
      cand.kind = Candidate::Stick;
      cand.collisionId = c.record.id;
      cand.direction = before.normalized();
      found.push_back(cand);
    }
  }
  std::sort(busy.begin(), busy.end());
  const bool held = std::any_of(active_.begin(), active_.end(), [](const ActiveCollision& c) {
    return c.friction == FrictionState::Rolling || c.friction == FrictionState::Static;
  });
  if (held) {
    evaluate(to, span, scratchRates_, &scratchLoads_);
    for (std::size_t k = 0; k < active_.size(); ++k) {
      const ActiveCollision& c = active_[k];
      if (c.friction != FrictionState::Rolling && c.friction != FrictionState::Static) continue;
      const double bound = c.frictionLaw->staticCoefficient;
      if (scratchLoads_[k].required > bound * scratchLoads_[k].normal && c.requiredTangential <= bound * c.force) {
        Candidate cand;
        cand.kind = Candidate::Slide;
        cand.collisionId = c.record.id;
        found.push_back(cand);
      }
    }
  }
  auto consider = [&](int i, int j, bool wall) {
    const Key key{i, j, wall};
    if (std::binary_search(busy.begin(), busy.end(), key)) return;
    const auto it = residual_.find(key);
    const double reference = it == residual_.end() ? 0.0 : it->second;
    if (geometryOf(to, i, j, wall).overlap - reference > 0) {  // Def. 1 (re-contact: past the residual)
      Candidate cand;
      cand.kind = Candidate::Begin;
      cand.i = i;
      cand.j = j;
      cand.wall = wall;
      cand.reference = reference;
      found.push_back(cand);
    }
  };
  touching_.find(to.position, radius_, pairs_);
  for (auto [i, j] : pairs_) consider(i, j, false);
  for (int i = 0; i < static_cast<int>(spheres_.size()); ++i)
    for (int w = 0; w < static_cast<int>(walls_.size()); ++w)
      if (walls_[w].distance(to.position.col(i)) < radius_[i]) consider(i, w, true);
  return found;
}

void World::step() {
  const double dt = settings_.timeStep;
  const double tolerance = settings_.locateTolerance * dt;
  double target = startTime_ + static_cast<double>(gridIndex_ + 1) * dt;
  if (target - state_.t <= tolerance) {  // an event landed on the grid point
    ++gridIndex_;
    target += dt;
  }
  const double h = target - state_.t;
  const MotionState from = state_;
  integrator_.advance(from, h, trial_);
  std::vector<Candidate> candidates = detect(from, trial_);
  ++steps_;
  if (candidates.empty()) return completeRegularStep(trial_, from.t);

  locate(from, h, candidates);
  // Events the trial step saw but the RK4 re-step does not (the two differ by the integration
  // error) are not inside this step after all.
  std::erase_if(candidates, [](const Candidate& c) { return c.tau < 0; });
  if (candidates.empty()) {
    integrator_.rungeKutta4(from, h, located_);
    return completeRegularStep(located_, from.t);
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.tau < b.tau || (a.tau == b.tau && a.kind < b.kind);
  });
  const double first = candidates.front().tau;
  stalled_ = first > 0 ? 0 : stalled_ + 1;
  if (stalled_ > 1000) {
    std::ostringstream msg;
    msg << "more than 1000 collision events at t = " << from.t << " s without the time advancing";
    throw std::runtime_error(msg.str());
  }
  if (first > 0) {
    integrator_.rungeKutta4(from, first, located_);
    commit(located_, StepSpan{from.t, located_.t});
  }
  if (h - first <= tolerance) ++gridIndex_;

  std::set<int> ended;
  for (const Candidate& cand : candidates) {
    if (cand.tau > first + tolerance) break;
    switch (cand.kind) {
      case Candidate::Begin:
        begin(cand);
        ++events_;
        break;
      case Candidate::Kink:  // nothing to do: the step stops at the kink and the integrator restarts
        break;
      case Candidate::Stick:
        if (!ended.count(cand.collisionId)) active_[indexOf(cand.collisionId)].friction = FrictionState::Rolling;
        break;
      case Candidate::Slide:
        if (!ended.count(cand.collisionId)) active_[indexOf(cand.collisionId)].friction = FrictionState::Sliding;
        break;
      case Candidate::EndOverlap:
      case Candidate::EndForce:
        if (ended.insert(cand.collisionId).second) {
          end(indexOf(cand.collisionId),
              cand.kind == Candidate::EndOverlap ? EndCriterion::OverlapClosed : EndCriterion::ForceVanished);
          ++events_;
        }
        break;
    }
  }
  restartAfterEvents();
}

// The sub-step tau at which the first of the candidates happens (Defs. 1-2), by re-stepping from
// `from` with RK4: each re-step serves every candidate, and the search is for the earliest
// crossing of any of them (the largest of their crossing functions), since the step is cut there
// and the next step finds the others again. Located one by one, a step with k candidates would cost
// k searches, and the k sub-steps they split a grid step into k^2/2. Sets tau to that time for the
// candidates that have crossed by it, within the tolerance, and to -1 for the others (and for all,
// if none crosses inside [0, h]).
void World::locate(const MotionState& from, double h, std::vector<Candidate>& candidates) {
  const double tolerance = settings_.locateTolerance * settings_.timeStep;
  const bool slides = std::any_of(candidates.begin(), candidates.end(),
                                  [](const Candidate& c) { return c.kind == Candidate::Slide; });
  // Candidate k's crossing function at the state `s` reached at `tau`: >= 0 once its event happened.
  auto crossing = [&](const Candidate& cand, const MotionState& s, double tau) {
    if (cand.kind == Candidate::Begin) return geometryOf(s, cand.i, cand.j, cand.wall).overlap - cand.reference;
    const ActiveCollision& collision = active_[indexOf(cand.collisionId)];
    ContactGeometry geometry;
    switch (cand.kind) {
      case Candidate::EndOverlap: return -sampleOf(s, collision, geometry).overlap;  // eq24
      case Candidate::EndForce:  // eq25
        return -collision.law->force(sampleOf(s, collision, geometry), StepSpan{from.t, from.t + tau});
      case Candidate::Slide: {  // scratchLoads_ hold the loads at `s`
        const auto k = static_cast<std::size_t>(&collision - active_.data());
        return scratchLoads_[k].required - collision.frictionLaw->staticCoefficient * scratchLoads_[k].normal;
      }
      case Candidate::Stick: {
        const Vec3 slip = slipOf(s, collision);
        return std::max(collision.frictionLaw->eps2 - slip.norm(), -slip.dot(cand.direction));
      }
      default:  // Kink
        return -collision.law->branchIndicator(sampleOf(s, collision, geometry));
    }
  };
  // Every candidate's crossing at tau, each tau re-stepped once (the search asks for its ends
  // again); a deque, so that the values handed out stay where they are as more are added.
  struct Crossings {
    double tau;
    std::vector<double> values;
  };
  std::deque<Crossings> seen;
  const std::optional<NearResteps> near = collisionsNear(candidates);
  const RateFunction nearRates = [&](const MotionState& s, const StepSpan& span, MotionRates& out) {
    evaluate(s, span, out, nullptr, &near->collisions, &near->spheres);
  };
  auto crossingsAt = [&](double tau) -> const std::vector<double>& {
    for (const Crossings& c : seen)
      if (c.tau == tau) return c.values;
    const MotionState* s = &from;
    if (tau > 0) {
      if (near)
        integrator_.rungeKutta4(from, tau, located_, nearRates, near->spheres);
      else
        integrator_.rungeKutta4(from, tau, located_);
      s = &located_;
    }
    if (slides) evaluate(*s, StepSpan{from.t, from.t + tau}, scratchRates_, &scratchLoads_);
    Crossings& c = seen.emplace_back(Crossings{tau, std::vector<double>(candidates.size())});
    for (std::size_t k = 0; k < candidates.size(); ++k) c.values[k] = crossing(candidates[k], *s, tau);
    return c.values;
  };
  // The candidates inside the step: crossed at its start, or crossed at its end by the re-step (the
  // trial step that found them differs from it by the integration error). A value that is not
  // finite locates nothing for its candidate, as in locateCrossing.
  const std::vector<double>& atStart = crossingsAt(0.0);
  const std::vector<double>& atEnd = crossingsAt(h);
  std::vector<char> inside(candidates.size());
  for (std::size_t k = 0; k < candidates.size(); ++k)
    inside[k] = atStart[k] >= 0 || (std::isfinite(atStart[k]) && std::isfinite(atEnd[k]) && atEnd[k] >= 0);
  // The largest of their crossings: the first event has happened once it is >= 0.
  auto earliest = [&](double tau) {
    const std::vector<double>& values = crossingsAt(tau);
    double largest = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < values.size(); ++k)
      if (inside[k] && std::isfinite(values[k])) largest = std::max(largest, values[k]);
    return largest;
  };
  const double first = locateCrossing(earliest, h, tolerance);
  if (first < 0) {
    for (Candidate& cand : candidates) cand.tau = -1;
    return;
  }
  // Those within the tolerance after it happen at it too, as they would be located to it.
  const std::vector<double>& atFirst = crossingsAt(first);
  const std::vector<double>& justAfter = crossingsAt(std::min(first + tolerance, h));
  for (std::size_t k = 0; k < candidates.size(); ++k)
    candidates[k].tau = inside[k] && (atFirst[k] >= 0 || justAfter[k] >= 0) ? first : -1;
}

std::pair<int, int> World::spheresOf(const Candidate& cand) const {
  if (cand.kind == Candidate::Begin) return {cand.i, cand.wall ? -1 : cand.j};
  const ActiveCollision& c = active_[indexOf(cand.collisionId)];
  return {c.i, c.record.withWall ? -1 : c.j};
}

// The re-steps that locate the candidates need the motion of their spheres alone. RK4's result for
// a sphere reads its own rates at four stages, each stage's state reads the rates before it, and a
// sphere's rates read the states of the spheres it collides with: so a sphere three collisions
// away can still change the result, one further cannot. The collisions of the spheres within three
// collisions of a candidate's give its spheres the bits of a re-step of the whole system, at the
// cost of those collisions. Not for a slide, whose crossing reads its collision's loads, nor with
// held contacts, whose forces read both bodies' other collisions (each stage reaches two
// further); nor when the neighbourhood is most of the system anyway.
std::optional<World::NearResteps> World::collisionsNear(const std::vector<Candidate>& candidates) const {
  constexpr int reach = 3;
  if (!settings_.nearResteps) return std::nullopt;
  for (const Candidate& cand : candidates)
    if (cand.kind == Candidate::Slide) return std::nullopt;
  for (const ActiveCollision& c : active_)
    if (c.friction == FrictionState::Rolling || c.friction == FrictionState::Static) return std::nullopt;
  const std::size_t n = spheres_.size();
  std::vector<std::size_t> seeds;
  for (const Candidate& cand : candidates) {
    const auto [i, j] = spheresOf(cand);
    seeds.push_back(static_cast<std::size_t>(i));
    if (j >= 0) seeds.push_back(static_cast<std::size_t>(j));
  }
  // Breadth first from the candidates' spheres, `reach` collisions out (walls join no spheres here).
  std::vector<char> near;
  const std::vector<std::size_t> reached = CollisionGraph(active_, n, walls_.size(), false).reach(seeds, reach, near);
  if (2 * reached.size() > n) return std::nullopt;
  NearResteps out;
  out.spheres.assign(reached.begin(), reached.end());
  for (std::size_t k = 0; k < active_.size(); ++k) {
    const ActiveCollision& c = active_[k];
    if (!near[static_cast<std::size_t>(c.i)] && (c.record.withWall || !near[static_cast<std::size_t>(c.j)])) continue;
    out.collisions.push_back(k);
    // A listed collision's far end, one past the reach: its motion is re-stepped too.
    for (const int b : {c.i, c.record.withWall ? -1 : c.j})
      if (b >= 0 && !near[static_cast<std::size_t>(b)]) out.spheres.push_back(b);
  }
  std::sort(out.spheres.begin(), out.spheres.end());
  out.spheres.erase(std::unique(out.spheres.begin(), out.spheres.end()), out.spheres.end());
  return out;
}

// A step without located events: commit it, then apply Def. 3 (eq26), which ends a collision at
// the step where R -> 0+ falls below the threshold without crossing zero.
void World::completeRegularStep(const MotionState& s, double from) {
  stalled_ = 0;
  commit(s, StepSpan{from, s.t});
  ++gridIndex_;
  bool ended = false;
  for (std::size_t k = active_.size(); k-- > 0;) {
    const ActiveCollision& c = active_[k];
    if (forceDecayed(c.rawForce, c.previousRawForce, c.record.peakForce, settings_.decayThreshold, c.normalVelocity,
                     c.record.normalVelocityBegin)) {
      end(k, EndCriterion::ForceDecayed);
      ++events_;
      ended = true;
    }
  }
  if (ended)
    restartAfterEvents();
  else
    notify(CommitKind::Step);
}

// The set of collisions changed at the current time: the forces jump, so the multistep history
// restarts from here.
void World::restartAfterEvents() {
  integrator_.restart();
  refreshCommitted(StepSpan{state_.t, state_.t});
  integrator_.accept(state_, rates_);
  notify(CommitKind::Event);
}

std::size_t World::indexOf(int collisionId) const {
  const auto it = std::find_if(active_.begin(), active_.end(),
                               [collisionId](const ActiveCollision& c) { return c.record.id == collisionId; });
  return static_cast<std::size_t>(it - active_.begin());
}

void World::advanceTo(double t) {
  const double tolerance = settings_.locateTolerance * settings_.timeStep;
  while (state_.t < t - tolerance) step();
}

// Bodies connected to the new collision through collisions going on now (spheres i, walls n + w).
int World::clusterSize(const Candidate& cand) const {
  const std::size_t n = spheres_.size();
  const std::size_t other = cand.wall ? n + static_cast<std::size_t>(cand.j) : static_cast<std::size_t>(cand.j);
  std::vector<char> member;
  return static_cast<int>(
      CollisionGraph(active_, n, walls_.size(), true).reach({static_cast<std::size_t>(cand.i), other}, -1, member).size());
}

void World::begin(const Candidate& cand) {
  ActiveCollision c;
  c.i = cand.i;
  c.j = cand.j;
  c.record.withWall = cand.wall;
  c.record.id = nextId_++;
  c.record.first = spheres_[cand.i].id;
  c.record.second = cand.wall ? walls_[cand.j].id : spheres_[cand.j].id;
  c.record.beginTime = state_.t;
  c.record.referenceOverlap = cand.reference;
  c.lawType = cand.wall ? laws_.walls.get() : laws_.spheres.get();
  ContactGeometry g;
  const NormalSample sample = sampleOf(state_, c, g);
  c.record.normalVelocityBegin = sample.rate;
  c.record.clusterSize = clusterSize(cand);
  c.law = c.lawType->begin(sample, CollisionContext{c.record.clusterSize, c.record.referenceOverlap});
  c.frame = ContactFrame::atBegin(g.normal);
  c.geometry = g;
  c.normalVelocity = sample.rate;
  c.frictionLaw = cand.wall ? &laws_.wallFriction : &laws_.sphereFriction;
  if (c.frictionLaw->enabled()) c.friction = frictionStateAtBegin(slipOf(state_, c).norm(), *c.frictionLaw);
  active_.push_back(std::move(c));
}

Outcome World::classify(const ActiveCollision& c, EndCriterion criterion) const {
  const bool wall = c.record.withWall;
  const ContactGeometry g = geometryOf(state_, c.i, c.j, wall);
  const Vec3 wi = state_.omega.col(c.i);
  const Vec3 wj = wall ? Vec3::Zero() : Vec3(state_.omega.col(c.j));
  const Vec3 vj = wall ? Vec3::Zero() : Vec3(state_.velocity.col(c.j));
  const RelativeVelocity u = relativeVelocity(g, state_.velocity.col(c.i), wi, vj, wj);
  return classifyOutcome(criterion, g, u, wi, wj, radius_[c.i], c.record.normalVelocityBegin);
}

void World::end(std::size_t index, EndCriterion criterion) {
  ActiveCollision& c = active_[index];
  CollisionRecord rec = c.record;
  ContactGeometry g;
  NormalSample sample = sampleOf(state_, c, g);
  if (criterion == EndCriterion::ForceDecayed && sample.rate > 0) {  // the pair sticks (forceDecayed)
    stopApproach(state_.velocity, c.i, rec.withWall ? -1 : c.j, g.normal, sample.rate, spheres_[c.i].mass,
                 rec.withWall ? 0.0 : spheres_[c.j].mass);
    sample = sampleOf(state_, c, g);
  }
  closeRecord(rec, criterion, state_.t, g.overlap, sample.rate);
  rec.outcome = classify(c, criterion);
  const Key key{c.i, c.j, rec.withWall};
  if (const double residual = residualAfter(g.overlap); residual > 0)
    residual_[key] = residual;
  else
    residual_.erase(key);
  active_.erase(active_.begin() + static_cast<std::ptrdiff_t>(index));
  logEnded(rec);
}

void World::finish() {
  for (ActiveCollision& c : active_) {
    CollisionRecord rec = c.record;
    closeUnfinished(rec, c.geometry.overlap, c.normalVelocity);
    logEnded(rec);
  }
  active_.clear();
  std::sort(log_.begin(), log_.end(), [](const CollisionRecord& a, const CollisionRecord& b) { return a.id < b.id; });
  if (sink_) releaseInIdOrder(log_, nextId_, *sink_);
}

void World::logEnded(const CollisionRecord& rec) {
  if (sink_)
    holdInIdOrder(log_, rec, lowestOpenId(), *sink_);
  else
    log_.push_back(rec);
}

int World::lowestOpenId() const {
  int lowest = nextId_;
  for (const ActiveCollision& c : active_) lowest = std::min(lowest, c.record.id);
  return lowest;
}

void World::streamCollisions(CollisionSink* sink) {
  sink_ = sink;
  if (sink_) releaseInIdOrder(log_, lowestOpenId(), *sink_);  // what an in-memory log held before
}

std::vector<ContactView> World::contacts() const {
  std::vector<ContactView> out;
  out.reserve(active_.size());
  for (const ActiveCollision& c : active_)
    out.push_back(ContactView{c.i, c.j, c.record, c.geometry, c.normalVelocity, c.force, c.tangentialForce, c.friction,
                              c.frame});
  return out;
}

void World::observeCommits(CommitObserver observer) {
  if (!observer) {
    observer_ = nullptr;
    return;
  }
  observer_ = [observer = std::move(observer)](const World& w, CommitKind kind) { observer(w, kind); };
}

ContactGeometry World::pairGeometry(int i, int j) const { return geometryOf(state_, i, j, false); }

double World::pairNormalVelocity(int i, int j) const {
  return normalVelocityOf(state_, pairGeometry(i, j), i, j, false);
}

Vec3 World::contactForce(int sphere) const {
  return spheres_[sphere].mass * (Vec3(rates_.acceleration.col(sphere)) - settings_.gravity);
}

Vec3 World::contactTorque(int sphere) const {
  return spheres_[sphere].inertia * Vec3(rates_.angularAcceleration.col(sphere));
}

double World::kineticEnergy() const { return fracviz::kineticEnergy(spheres_, state_); }

Vec3 World::momentum() const { return fracviz::momentum(spheres_, state_); }

Vec3 World::angularMomentum() const { return fracviz::angularMomentum(spheres_, state_); }

namespace {
// Tags that mark the parts of a saved world: a misaligned or foreign state fails where it starts.
constexpr std::uint32_t worldTag = 0x57524C44;      // "WRLD"
constexpr std::uint32_t collisionTag = 0x434F4C4C;  // "COLL"
constexpr std::uint32_t endTag = 0x454E4421;        // "END!"
constexpr std::int64_t worldFormat = 2;  // 2: the friction fields in the engines' shared order (putFriction)

void put(StateWriter& out, const ContactGeometry& g) {
  out.putDouble(g.overlap);
  out.putDouble(g.width);
  for (const Vec3* v : {&g.normal, &g.point, &g.branchI, &g.branchJ}) out.putVector(*v);
}

ContactGeometry getGeometry(StateReader& in) {
  ContactGeometry g;
  g.overlap = in.getDouble();
  g.width = in.getDouble();
  for (Vec3* v : {&g.normal, &g.point, &g.branchI, &g.branchJ}) *v = in.getVector();
  return g;
}

void putMatrices(StateWriter& out, std::initializer_list<const Eigen::Matrix3Xd*> matrices) {
  for (const Eigen::Matrix3Xd* m : matrices) out.putMatrix(*m);
}
}  // namespace

void World::save(StateWriter& out) const {
  putHeader(out, worldTag, worldFormat, spheres_.size(), walls_.size());
  out.putDouble(state_.t);
  putMatrices(out, {&state_.position, &state_.velocity, &state_.omega});
  putMatrices(out, {&rates_.velocity, &rates_.acceleration, &rates_.angularAcceleration});
  integrator_.save(out);
  out.putInt(gridIndex_);
  out.putDouble(startTime_);
  out.putInt(nextId_);
  out.putCount(steps_);
  out.putCount(events_);
  out.putInt(stalled_);
  out.putSize(residual_.size());
  for (const auto& [key, overlap] : residual_) {
    out.putInt(key.i);
    out.putInt(key.j);
    out.putBool(key.wall);
    out.putDouble(overlap);
  }
  out.putSize(log_.size());
  for (const CollisionRecord& r : log_) putRecord(out, r);
  out.putSize(active_.size());
  for (const ActiveCollision& c : active_) {
    out.putTag(collisionTag);
    putRecord(out, c.record);
    out.putInt(c.i);
    out.putInt(c.j);
    put(out, c.geometry);
    for (double v : {c.normalVelocity, c.rawForce, c.force, c.previousRawForce}) out.putDouble(v);
    putFriction(out, c.friction, c.frame, c.tangentialForce, c.requiredTangential);
    c.law->save(out);
  }
  out.putTag(endTag);
}

void World::restore(StateReader& in) {
  expectHeader(in, worldTag, "a saved world", worldFormat, spheres_.size(), walls_.size());
  const std::size_t n = spheres_.size(), walls = walls_.size();
  MotionState state;
  state.t = in.getDouble();
  for (Eigen::Matrix3Xd* m : {&state.position, &state.velocity, &state.omega}) *m = getSphereMatrix(in, n);
  MotionRates rates;
  for (Eigen::Matrix3Xd* m : {&rates.velocity, &rates.acceleration, &rates.angularAcceleration}) *m = getSphereMatrix(in, n);
  integrator_.restore(in);
  const long long gridIndex = in.getInt();
  const double startTime = in.getDouble();
  const int nextId = in.getInt(1, INT32_MAX, "a next collision id");
  const std::uintmax_t steps = in.getCount(), events = in.getCount();
  const int stalled = in.getInt(0, INT32_MAX, "a stall count");
  const int sphereCount = static_cast<int>(n), wallCount = static_cast<int>(walls);
  auto index = [&](bool wall, bool second) {
    return in.getInt(0, (wall && second ? wallCount : sphereCount) - 1, "a body index out of range:");
  };
  std::map<Key, double> residual;
  for (std::size_t k = in.getSize(); k-- > 0;) {
    const std::int64_t i = in.getInt(), j = in.getInt();
    const bool wall = in.getBool();
    if (i < 0 || i >= sphereCount || j < 0 || j >= (wall ? wallCount : sphereCount))
      throw StateArchiveError("the engine state holds a residual overlap of bodies out of range");
    residual[Key{static_cast<int>(i), static_cast<int>(j), wall}] = in.getDouble();
  }
  CollisionLog log(in.getSize());
  for (CollisionRecord& r : log) r = getRecord(in);
  std::vector<ActiveCollision> active(in.getSize());
  for (ActiveCollision& c : active) {
    in.expectTag(collisionTag, "a collision in progress");
    c.record = getRecord(in);
    c.i = index(c.record.withWall, false);
    c.j = index(c.record.withWall, true);
    c.geometry = getGeometry(in);
    for (double* v : {&c.normalVelocity, &c.rawForce, &c.force, &c.previousRawForce}) *v = in.getDouble();
    getFriction(in, c.friction, c.frame, c.tangentialForce, c.requiredTangential);
    c.lawType = c.record.withWall ? laws_.walls.get() : laws_.spheres.get();
    c.frictionLaw = c.record.withWall ? &laws_.wallFriction : &laws_.sphereFriction;
    // The law's own state class for this collision (its a may depend on the cluster), then its history.
    c.law = c.lawType->begin(NormalSample{c.record.beginTime, 0.0, c.record.normalVelocityBegin},
                             CollisionContext{c.record.clusterSize, c.record.referenceOverlap});
    c.law->restore(in);
  }
  in.expectTag(endTag, "the end of the saved world");
  state_ = std::move(state);
  rates_ = std::move(rates);
  gridIndex_ = gridIndex;
  startTime_ = startTime;
  nextId_ = nextId;
  steps_ = static_cast<std::size_t>(steps);
  events_ = static_cast<std::size_t>(events);
  stalled_ = stalled;
  residual_ = std::move(residual);
  log_ = std::move(log);
  active_ = std::move(active);
}

}  // namespace fracviz
