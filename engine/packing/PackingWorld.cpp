#include "engine/packing/PackingWorld.hpp"

#include "engine/contact/CollisionOutcome.hpp"
#include "engine/contact/ContactLifecycle.hpp"
#include "engine/contact/FixedStepContact.hpp"
#include "engine/contact/FixedStepFriction.hpp"
#include "engine/friction/RollingConstraint.hpp"
#include "engine/core/ContactGeometry.hpp"
#include "engine/events/DriftCrossing.hpp"
#include "engine/laws/fractional/FixedStepMemory.hpp"
#include "engine/core/MotionTotals.hpp"
#include "engine/core/Prefetch.hpp"
#include "engine/packing/Parallel.hpp"
#include "engine/contact/EngineArchive.hpp"
#include "engine/core/StateArchive.hpp"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cmath>
#include <iterator>
#include <new>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>

namespace fracviz {

// The fixed-step memories' records are prefetched by entry, recordAhead entries ahead of the one
// the sweep is at (about four spheres' worth), whether that entry is in use or not: the records are
// then read as one stream, in the entries' order. Choosing the entries in use costs more than the
// lines it saves: a loop over a sphere's entries that skipped the others took about two
// mispredicted branches per particle-step (the entries in use follow no pattern a predictor
// learns), and a choice without a branch (a mask) 36 instructions per entry, as fast at 8,000
// spheres of the dense scene and 4-8 % slower at 64,000 and 216,000 (docs/performance.md, "The
// record stream").
constexpr std::size_t recordAhead = 12;

namespace {
// The lines of the records' array for `entries` neighbour entries (MemoryLine, in the entries'
// order, so that the sweep streams through the ones in use): theirs, then room for the sweep's
// prefetch to run recordAhead records past the last one (and prefetchRecord's 2 lines past a
// record shorter than 3 lines), so that it needs no bound (never in use).
std::size_t memoryLinesFor(const FixedStepLaw& law, std::size_t entries) {
  return law.memoryLines == 0 ? 0 : (entries + recordAhead) * law.memoryLines + 2;
}
}  // namespace

struct PackingEnded {
  int i = 0, j = 0;
  bool wall = false;
  CollisionRecord record;
  bool logged = true;  // false: without a collision log, kept only for its stick (stillClosing)
};

struct PackingConstraint {
  int i = 0, j = 0;  // j: a sphere, or a wall index
  std::size_t entry = 0;
  ContactGeometry g;
  double normalForce = 0;
};

// The contacts of a chunk of consecutive spheres (frictionChunk), on a cache line of its own: the
// threads take chunks as they go, and push at every rolling contact.
constexpr Eigen::Index frictionChunk = 256;
struct alignas(64) PackingConstraints {
  std::vector<PackingConstraint> pairs, walls;
};

namespace {

// Entry e's record of the fixed-step memory, or null if the law keeps none.
FixedStepMemory::Record* memoryRecord(std::vector<MemoryLine>& memory, const FixedStepLaw& law, std::size_t e) {
  if (!law.fixedStep) return nullptr;
  return std::launder(reinterpret_cast<FixedStepMemory::Record*>(memory[e * law.memoryLines].bytes));
}
const FixedStepMemory::Record* memoryRecord(const std::vector<MemoryLine>& memory, const FixedStepLaw& law,
                                            std::size_t e) {
  if (!law.fixedStep) return nullptr;
  return std::launder(reinterpret_cast<const FixedStepMemory::Record*>(memory[e * law.memoryLines].bytes));
}

// The law states of sphere i's collisions (the pairs it owns, or its walls) towards the cache: they sit
// wherever the heap put them when each collision began, so without this every one is a miss the
// sweep waits for. Issued a few spheres ahead of the sweep (prefetchAhead).
// Both prefetch helpers are always inlined: GCC 12 takes an out-of-line function whose only statements
// are prefetches for one without side effects and deletes its calls (docs/performance.md, "The
// record prefetch").
constexpr std::size_t prefetchAhead = 4;
[[gnu::always_inline]] inline void prefetchLawStates(const std::vector<StepHistory>& histories,
                                                     const std::uint8_t* status, std::size_t first, std::size_t last) {
  for (std::size_t e = first; e < last; ++e) {
    if (status[e] != Active || histories[e].lawHotBytes == 0) continue;
    prefetchBytes(histories[e].law.get(), histories[e].lawHotBytes);
  }
}

// The sweep at `entry` prefetches the record recordAhead entries on, of `lines` > 0 (the caller
// tests it, or has a version without records: pairsOf). Its first three lines without a loop (the
// dense scene's law has 3-line records), and no bound: the array runs on past the last entry
// (memoryLinesFor). A loop over the lines, with the bound, took 26 instructions per
// entry (docs/performance.md, "The record prefetch").
[[gnu::always_inline]] inline void prefetchRecord(const std::vector<MemoryLine>& memory, std::size_t lines,
                                                  std::size_t entry) {
  const MemoryLine* record = memory.data() + (entry + recordAhead) * lines;
  __builtin_prefetch(record);
  __builtin_prefetch(record + 1);
  __builtin_prefetch(record + 2);
  for (std::size_t l = 3; l < lines; ++l) __builtin_prefetch(record + l);
}

// Moves the slots of the old rows that hold a state to the same pair in the new rows (both sorted).
struct Slots {
  std::vector<std::uint8_t>& status;
  std::vector<StepContact>& contacts;
  std::vector<StepHistory>& histories;
  std::vector<StepFriction>& frictions;  // empty when that friction is off
  std::vector<MemoryLine>& memory;   // memoryLines per entry (empty without a fixed-step memory)
  std::size_t memoryLines;
};
template <class PartnerOld, class PartnerNew>
void carry(Slots from, std::size_t oldBegin, std::size_t oldEnd, PartnerOld oldPartner, Slots to,
           std::size_t newBegin, std::size_t newEnd, PartnerNew newPartner) {
  std::size_t k = newBegin;
  for (std::size_t e = oldBegin; e < oldEnd; ++e) {
    if (from.status[e] == Apart) continue;
    const int partner = oldPartner(e);
    while (k < newEnd && newPartner(k) < partner) ++k;
    if (k < newEnd && newPartner(k) == partner) {
      to.status[k] = from.status[e];
      to.contacts[k] = from.contacts[e];
      to.histories[k] = std::move(from.histories[e]);
      if (!from.frictions.empty()) to.frictions[k] = from.frictions[e];
      if (from.status[e] == Active && from.memoryLines > 0)
        std::copy_n(from.memory.begin() + static_cast<std::ptrdiff_t>(e * from.memoryLines), from.memoryLines,
                    to.memory.begin() + static_cast<std::ptrdiff_t>(k * from.memoryLines));
    }
    // else: unreachable for a pair that overlaps (it is inside the new list's reach)
  }
}

}  // namespace

PackingWorld::PackingWorld(std::vector<Sphere> spheres, std::vector<Wall> walls, MotionState initial,
                           Interactions laws, PackingSettings settings)
    : spheres_(std::move(spheres)), walls_(std::move(walls)), laws_(std::move(laws)), settings_(settings),
      threads_(threadsFor(settings.threads)), blocks_(threads_), state_(std::move(initial)),
      neighbours_(1.0, threads_) {  // replaced below, once the skin is known
  const auto n = static_cast<Eigen::Index>(spheres_.size());
  if (state_.position.cols() != n || state_.velocity.cols() != n || state_.omega.cols() != n)
    throw std::invalid_argument("PackingWorld: the initial state must have one column per sphere");
  if (!laws_.spheres || !laws_.walls) throw std::invalid_argument("PackingWorld: both normal laws must be set");
  if (!(settings_.timeStep > 0) || !std::isfinite(settings_.timeStep))
    throw std::invalid_argument("PackingWorld: the time step must be > 0");
  if (!(settings_.skin >= 0) || !std::isfinite(settings_.skin))
    throw std::invalid_argument("PackingWorld: the skin must be >= 0 (0: a tenth of the smallest diameter)");
  if (settings_.threads < 0) throw std::invalid_argument("PackingWorld: threads must be >= 0 (0: OpenMP's default)");
  for (const Sphere& s : spheres_) {
    if (!(s.radius > 0) || !(s.mass > 0)) throw std::invalid_argument("PackingWorld: every sphere needs radius > 0 and mass > 0");
    radius_.push_back(s.radius);
    inverseMass_.push_back(1 / s.mass);
  }
  if (settings_.skin == 0 && n > 0) settings_.skin = 0.2 * *std::min_element(radius_.begin(), radius_.end());
  neighbours_ = NeighbourList(settings_.skin > 0 ? settings_.skin : 1.0, threads_);
  sphereLaw_ = std::make_unique<FixedStepLaw>(*laws_.spheres, settings_.timeStep);
  wallLaw_ = std::make_unique<FixedStepLaw>(*laws_.walls, settings_.timeStep);
  endedByThread_.resize(static_cast<std::size_t>(threads_));
  beyondRadiusByThread_.resize(static_cast<std::size_t>(threads_));
  sphereFriction_ = laws_.sphereFriction.enabled();
  wallFriction_ = laws_.wallFriction.enabled();
  if (sphereFriction_ || wallFriction_) {
    constraintsByChunk_.resize(static_cast<std::size_t>((n + frictionChunk - 1) / frictionChunk));
    heldContacts_.assign(spheres_.size(), 0);
  }
  startTime_ = state_.t;
  acceleration_.setZero(3, n);
  angularAcceleration_.setZero(3, n);

  neighbours_.build(state_.position, radius_, walls_);
  pairContacts_.resize(neighbours_.pairCount());
  wallContacts_.resize(neighbours_.wallPairCount());
  pairHistories_.resize(neighbours_.pairCount());
  wallHistories_.resize(neighbours_.wallPairCount());
  pairMemory_.resize(memoryLinesFor(*sphereLaw_, neighbours_.pairCount()));
  wallMemory_.resize(memoryLinesFor(*wallLaw_, neighbours_.wallPairCount()));
  pairStatus_.assign(neighbours_.pairCount(), Apart);
  wallStatus_.assign(neighbours_.wallPairCount(), Apart);
  if (sphereFriction_) pairFrictions_.assign(neighbours_.pairCount(), StepFriction{});
  if (wallFriction_) wallFrictions_.assign(neighbours_.wallPairCount(), StepFriction{});
  sizeForces();
  // Bodies touching at t = 0 (as World: within the tolerance times the smaller radius) start from
  // that overlap; deeper overlaps are errors.
  auto admit = [&](std::uint8_t& status, StepContact& c, double overlap, double smaller, auto&& what) {
    if (const double start = admitTouching(overlap, smaller, settings_.touchTolerance, state_.t, what); start > 0) {
      c.reference = start;
      status = Residual;
    }
  };
  for (std::size_t i = 0; i < spheres_.size(); ++i) {
    const Vec3 xi = state_.position.col(static_cast<Eigen::Index>(i));
    for (std::size_t e = neighbours_.first(i); e < neighbours_.first(i + 1); ++e) {
      const auto j = static_cast<std::size_t>(neighbours_.partner(e));
      const double overlap = sphereSphere(xi, radius_[i], state_.position.col(static_cast<Eigen::Index>(j)), radius_[j]).overlap;
      admit(pairStatus_[e], pairContacts_[e], overlap, std::min(radius_[i], radius_[j]), [&] {
        return "spheres " + std::to_string(spheres_[i].id) + " and " + std::to_string(spheres_[j].id);
      });
    }
    for (std::size_t e = neighbours_.firstWall(i); e < neighbours_.firstWall(i + 1); ++e) {
      const Wall& w = walls_[static_cast<std::size_t>(neighbours_.wall(e))];
      admit(wallStatus_[e], wallContacts_[e], radius_[i] - w.distance(xi), radius_[i], [&] {
        return "sphere " + std::to_string(spheres_[i].id) + " and wall " + std::to_string(w.id);
      });
    }
  }
  computeAccelerations(false);
  collectEnded();
}

PackingWorld::~PackingWorld() = default;
PackingWorld::PackingWorld(PackingWorld&&) noexcept = default;

void PackingWorld::sizeForces() {
  const auto entries = static_cast<Eigen::Index>(neighbours_.pairCount());
  pairForce_.setZero(3, entries);  // the collisions' forces follow at the next evaluation
  if (sphereFriction_) {
    pairTorqueI_.setZero(3, entries);
    pairTorqueJ_.setZero(3, entries);
    pairHeld_.assign(neighbours_.pairCount(), 0);
  }
  if (sphereFriction_ || wallFriction_) {
    const auto wallEntries = static_cast<Eigen::Index>(neighbours_.wallPairCount());
    wallForce_.setZero(3, wallEntries);
    wallTorque_.setZero(3, wallEntries);
  }
}

bool PackingWorld::computeAccelerations(bool kick) {
  const double t = state_.t, h = settings_.timeStep, decay = settings_.decayThreshold;
  const Eigen::Index n = state_.position.cols();
  const Eigen::Matrix3Xd& x = state_.position;
  Eigen::Matrix3Xd& v = state_.velocity;
  const Eigen::Matrix3Xd& w = state_.omega;
  const FixedStepLaw& sphereLaw = *sphereLaw_;
  const FixedStepLaw& wallLaw = *wallLaw_;
  const bool logging = settings_.collisionLog;
  const bool friction = sphereFriction_ || wallFriction_;
  bool finite = true;
  FRACVIZ_OMP(omp parallel num_threads(threads_) reduction(&& : finite))
  {
    const auto thread = static_cast<std::size_t>(currentThread());
    std::vector<PackingEnded>& ended = endedByThread_[thread];
    std::vector<OverlapBeyondRadius>& beyondRadius = beyondRadiusByThread_[thread];
    PackingConstraints* constraints = nullptr;  // with friction: the lists of the chunk being computed
    std::size_t unlogged = 0;  // ends counted, not recorded (no collision log)

    // The pairs of sphere i, each computed once: the force on i goes to pairForce_ (read by both).
    // Two versions, with the law's records (prefetched) and without: a test inside, per entry, cost
    // the linear law 2 % more instructions (docs/performance.md, "The record prefetch").
    auto pairsOf = [&](Eigen::Index ii, auto withRecords) {
      const auto i = static_cast<std::size_t>(ii);
      if (const std::size_t ahead = i + prefetchAhead; sphereLaw.keepsStates() && ahead < static_cast<std::size_t>(n))
        prefetchLawStates(pairHistories_, pairStatus_.data(), neighbours_.first(ahead), neighbours_.first(ahead + 1));
      const Vec3 xi = x.col(ii), vi = v.col(ii);
      const double ri = radius_[i];
      for (std::size_t e = neighbours_.first(i), last = neighbours_.first(i + 1); e < last; ++e) {
        if constexpr (withRecords) prefetchRecord(pairMemory_, sphereLaw.memoryLines, e);
        const int jj = neighbours_.partner(e);
        const auto j = static_cast<std::size_t>(jj);
        const Vec3 d = Vec3(x.col(jj)) - xi;
        const double reach = ri + radius_[j], distance2 = d.squaredNorm();
        std::uint8_t& status = pairStatus_[e];
        if (distance2 >= reach * reach && status != Active) {  // apart: the common case, read only
          if (status == Residual) status = Apart;
          continue;
        }
        const double distance = std::sqrt(distance2);
        const Vec3 normal = d * (1 / distance);  // from i towards j
        const Vec3 u = Vec3(v.col(jj)) - vi;
        const double rate = -u.dot(normal);  // d overlap / dt, > 0 approaching
        const double smaller = std::min(ri, radius_[j]);
        const double R = stepContact(
            status, pairContacts_[e], pairHistories_[e], memoryRecord(pairMemory_, sphereLaw, e), sphereLaw,
            reach - distance, rate, t, h, decay, smaller,
            [&](double reference) { return pairCrossing(d, u, reach - reference, h); },
            [&](CollisionRecord& record) {
              if (!logging) {
                ++unlogged;
                if (stillClosing(record)) ended.push_back(PackingEnded{static_cast<int>(i), jj, false, record, false});
                return;
              }
              const Vec3 wi = w.col(ii), wj = w.col(jj);
              const ContactGeometry g = sphereSphere(xi, ri, x.col(jj), radius_[j]);
              record.outcome = classifyOutcome(record.end, g, relativeVelocity(g, vi, wi, v.col(jj), wj), wi, wj, ri,
                                               record.normalVelocityBegin);
              ended.push_back(PackingEnded{static_cast<int>(i), jj, false, record});
            },
            [&](double deepest) {
              beyondRadius.push_back(OverlapBeyondRadius{spheres_[i].id, spheres_[j].id, false, t, deepest, smaller,
                                                         ri <= radius_[j] ? spheres_[i].id : spheres_[j].id});
            });
        Vec3 force = -R * normal;  // on i (eq30: -R_zeta); zero unless Active
        if (sphereFriction_) {
          StepFriction& f = pairFrictions_[e];
          TangentialLoad load;
          std::uint8_t held = 0;
          if (status != Active) {
            f = StepFriction{};  // ended, or no collision: the next one starts afresh
          } else if (R > 0) {
            const ContactGeometry g = sphereSphere(xi, ri, radius_[j], d, distance);
            const RotationalStop stop = rotationalStop(spheres_[i].inertia, spheres_[j].inertia, settings_.timeStep);
            if (!stepFriction(f, laws_.sphereFriction, g, vi, w.col(ii), v.col(jj), w.col(jj), R, stop, load)) {
              constraints->pairs.push_back(PackingConstraint{static_cast<int>(i), jj, e, g, R});
              held = 1;
            }
            force += load.force;
          } else {
            f.force = Vec3::Zero();
          }
          pairHeld_[e] = held;
          pairTorqueI_.col(static_cast<Eigen::Index>(e)) = load.torqueI;
          pairTorqueJ_.col(static_cast<Eigen::Index>(e)) = load.torqueJ;
        }
        pairForce_.col(static_cast<Eigen::Index>(e)) = force;
      }
    };
    auto pairs = [&](Eigen::Index ii) {
      if (sphereLaw.memoryLines > 0)
        pairsOf(ii, std::true_type{});
      else
        pairsOf(ii, std::false_type{});
    };
    // The second half kick of velocity Verlet, and the check that the state is still finite.
    auto kickOne = [&](Eigen::Index ii) {
      if (kick) {
        v.col(ii) += 0.5 * h * acceleration_.col(ii);
        if (friction) state_.omega.col(ii) += 0.5 * h * angularAcceleration_.col(ii);
      }
      finite = finite && v.col(ii).allFinite() && (!friction || w.col(ii).allFinite());
    };

    // Sphere i's pairs: its own in the list's order, then the pairs listed against it; with
    // friction also their torques, read in the same one pass over the entries (each sum in the
    // same order as alone). Returns how many of them are held.
    auto addPairs = [&](std::size_t i, Vec3& force, Vec3& torque) {
      int held = 0;
      if (!sphereFriction_) {
        for (std::size_t e = neighbours_.first(i), last = neighbours_.first(i + 1); e < last; ++e)
          force += pairForce_.col(static_cast<Eigen::Index>(e));
        for (std::size_t k = neighbours_.firstIncoming(i), last = neighbours_.firstIncoming(i + 1); k < last; ++k)
          force -= pairForce_.col(static_cast<Eigen::Index>(neighbours_.incoming(k)));
        return held;
      }
      for (std::size_t e = neighbours_.first(i), last = neighbours_.first(i + 1); e < last; ++e) {
        const auto entry = static_cast<Eigen::Index>(e);
        force += pairForce_.col(entry);
        torque += pairTorqueI_.col(entry);
        held += pairHeld_[e];
      }
      for (std::size_t k = neighbours_.firstIncoming(i), last = neighbours_.firstIncoming(i + 1); k < last; ++k) {
        const std::size_t e = neighbours_.incoming(k);
        const auto entry = static_cast<Eigen::Index>(e);
        force -= pairForce_.col(entry);
        torque += pairTorqueJ_.col(entry);
        held += pairHeld_[e];
      }
      return held;
    };

    // Sphere i's total: its own pairs in the list's order, the pairs listed against it, its walls;
    // then, if thenKick, the half kick.
    auto gather = [&](Eigen::Index ii, bool thenKick) {
      const auto i = static_cast<std::size_t>(ii);
      if (const std::size_t ahead = i + prefetchAhead; wallLaw.keepsStates() && ahead < static_cast<std::size_t>(n))
        prefetchLawStates(wallHistories_, wallStatus_.data(), neighbours_.firstWall(ahead), neighbours_.firstWall(ahead + 1));
      Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
      int held = addPairs(i, force, torque);
      const std::size_t wallLines = wallLaw.memoryLines;
      const Vec3 xi = x.col(ii), vi = v.col(ii);
      const double ri = radius_[i];
      for (std::size_t e = neighbours_.firstWall(i), last = neighbours_.firstWall(i + 1); e < last; ++e) {
        if (wallLines > 0) prefetchRecord(wallMemory_, wallLines, e);
        const int wi = neighbours_.wall(e);
        const Wall& wall = walls_[static_cast<std::size_t>(wi)];
        const double overlap = ri - wall.distance(xi);
        std::uint8_t& status = wallStatus_[e];
        if (overlap <= 0 && status != Active) {
          if (status == Residual) status = Apart;
          continue;
        }
        const double rate = -vi.dot(wall.normal);
        const double R = stepContact(
            status, wallContacts_[e], wallHistories_[e], memoryRecord(wallMemory_, wallLaw, e), wallLaw, overlap, rate,
            t, h, decay, ri,
            [&](double reference) { return wallCrossing(overlap - reference, rate, h); },
            [&](CollisionRecord& record) {
              if (!logging) {
                ++unlogged;
                if (stillClosing(record)) ended.push_back(PackingEnded{static_cast<int>(i), wi, true, record, false});
                return;
              }
              const Vec3 omega = w.col(ii);
              const ContactGeometry g = sphereWall(xi, ri, wall);
              record.outcome = classifyOutcome(record.end, g, relativeVelocity(g, vi, omega, Vec3::Zero(), Vec3::Zero()),
                                               omega, Vec3::Zero(), ri, record.normalVelocityBegin);
              record.withWall = true;
              ended.push_back(PackingEnded{static_cast<int>(i), wi, true, record});
            },
            [&](double deepest) {
              beyondRadius.push_back(OverlapBeyondRadius{spheres_[i].id, wall.id, true, t, deepest, ri, spheres_[i].id});
            });
        force += R * wall.normal;  // the wall's normal points into free space
        TangentialLoad load;
        if (wallFriction_) {
          StepFriction& f = wallFrictions_[e];
          std::uint8_t heldHere = 0;
          if (status != Active) {
            f = StepFriction{};
          } else if (R > 0) {
            const ContactGeometry g = sphereWall(xi, ri, wall);
            const RotationalStop stop = rotationalStop(spheres_[i].inertia, 0.0, settings_.timeStep);
            if (!stepFriction(f, laws_.wallFriction, g, vi, w.col(ii), Vec3::Zero(), Vec3::Zero(), R, stop, load)) {
              constraints->walls.push_back(PackingConstraint{static_cast<int>(i), wi, e, g, R});
              heldHere = 1;
            }
            force += load.force;
            torque += load.torqueI;
          } else {
            f.force = Vec3::Zero();
          }
          held += heldHere;
        }
        if (friction) {  // for regather, if a held contact's force changes
          wallForce_.col(static_cast<Eigen::Index>(e)) = R * wall.normal + load.force;
          wallTorque_.col(static_cast<Eigen::Index>(e)) = load.torqueI;
        }
      }
      acceleration_.col(ii) = settings_.gravity + force * inverseMass_[i];
      if (friction) {
        angularAcceleration_.col(ii) = torque / spheres_[i].inertia;
        heldContacts_[i] = static_cast<std::uint16_t>(held);
      }
      if (thenKick) kickOne(ii);
    };
    // With friction, once the held contacts' forces are known: sphere i's total again, from the
    // per-entry loads.
    auto regather = [&](Eigen::Index ii) {
      const auto i = static_cast<std::size_t>(ii);
      Vec3 force = Vec3::Zero(), torque = Vec3::Zero();
      addPairs(i, force, torque);
      for (std::size_t e = neighbours_.firstWall(i), last = neighbours_.firstWall(i + 1); e < last; ++e) {
        if (wallStatus_[e] != Active) continue;
        force += wallForce_.col(static_cast<Eigen::Index>(e));
        torque += wallTorque_.col(static_cast<Eigen::Index>(e));
      }
      acceleration_.col(ii) = settings_.gravity + force * inverseMass_[i];
      angularAcceleration_.col(ii) = torque / spheres_[i].inertia;
    };
    if (!friction) {
      // One sweep in increasing order over this thread's block of spheres: partners come after
      // their owner, so when the sweep reaches sphere j every pair of j is done if all its owners
      // are in the block, and nobody else reads j's velocity: j is gathered (and kicked) at once,
      // while its data is in cache. Spheres with an owner in an earlier block wait for the barrier.
      // The sums are the same whichever way a sphere is reached, so the result does not depend on
      // the blocks (whose sizes follow the threads' measured speed: blocks_).
      const int team = teamSize();
      const auto [from, to] = blocks_.of(static_cast<int>(thread), team, n);
      const auto start = std::chrono::steady_clock::now();
      for (Eigen::Index i = from; i < to; ++i) {
        pairs(i);
        if (neighbours_.lowestOwner(static_cast<std::size_t>(i)) >= from) gather(i, true);
      }
      const auto swept = std::chrono::steady_clock::now();
      FRACVIZ_OMP(omp barrier)
      const auto resumed = std::chrono::steady_clock::now();
      for (Eigen::Index i = from; i < to; ++i)
        if (neighbours_.lowestOwner(static_cast<std::size_t>(i)) < from) gather(i, true);
      if (team == blocks_.threads())
        blocks_.record(static_cast<int>(thread),
                       std::chrono::duration<double>(swept - start + (std::chrono::steady_clock::now() - resumed)).count());
    } else {
      // With friction the held contacts' forces need every other force on both bodies first
      // (eq37), and the velocities stay put until they are known: four passes, each over all
      // spheres. The sliding contacts' cost (elliptic integrals) is uneven, so the threads take
      // chunks of spheres as they go; each chunk lists its own held contacts. Each pass reads only
      // what the one before wrote, so nothing depends on the schedule.
      const auto chunks = static_cast<Eigen::Index>(constraintsByChunk_.size());
      auto spheresOf = [&](Eigen::Index c) { return std::pair{c * frictionChunk, std::min(n, (c + 1) * frictionChunk)}; };
      FRACVIZ_OMP(omp for schedule(dynamic, 1))
      for (Eigen::Index c = 0; c < chunks; ++c) {  // the pairs' loads, the held ones' as at the last step
        constraints = &constraintsByChunk_[static_cast<std::size_t>(c)];
        for (auto [i, end] = spheresOf(c); i < end; ++i) pairs(i);
      }
      FRACVIZ_OMP(omp for schedule(dynamic, 1))
      for (Eigen::Index c = 0; c < chunks; ++c) {  // the walls, the totals, the held contacts per sphere
        constraints = &constraintsByChunk_[static_cast<std::size_t>(c)];
        for (auto [i, end] = spheresOf(c); i < end; ++i) gather(i, false);
      }
      FRACVIZ_OMP(omp for schedule(dynamic, 1))
      for (Eigen::Index c = 0; c < chunks; ++c) holdRollingContacts(static_cast<std::size_t>(c));
      FRACVIZ_OMP(omp for schedule(static))
      for (Eigen::Index i = 0; i < n; ++i) {  // the totals of the spheres they touch, and the kick
        if (heldContacts_[static_cast<std::size_t>(i)] > 0) regather(i);
        kickOne(i);
      }
    }
    FRACVIZ_OMP(omp atomic)
    ended_ += unlogged;
  }
  if (!friction) blocks_.rebalance();
  return finite;
}

void PackingWorld::holdRollingContacts(std::size_t chunk) {
  auto response = [&](int b) {
    const Sphere& sphere = spheres_[static_cast<std::size_t>(b)];
    return BodyResponse{acceleration_.col(b), angularAcceleration_.col(b), sphere.mass, sphere.inertia,
                        heldContacts_[static_cast<std::size_t>(b)]};
  };
  // Its force, the change of its load since the first pass, and its state for the next step.
  auto hold = [&](const PackingConstraint& k, bool wall) {
    const FrictionParameters& p = wall ? laws_.wallFriction : laws_.sphereFriction;
    StepFriction& f = wall ? wallFrictions_[k.entry] : pairFrictions_[k.entry];
    const BodyResponse bi = response(k.i);
    const BodyResponse bj = wall ? BodyResponse{} : response(k.j);
    const Vec3 spin = Vec3(state_.omega.col(k.i)) - (wall ? Vec3::Zero() : Vec3(state_.omega.col(k.j)));
    const Vec3 change = settleHeld(f, p, k.g, bi, wall ? nullptr : &bj, spin, k.normalForce, settings_.timeStep);
    const auto e = static_cast<Eigen::Index>(k.entry);
    if (wall) {
      wallForce_.col(e) += change;
      wallTorque_.col(e) += k.g.branchI.cross(change);
    } else {
      pairForce_.col(e) += change;
      pairTorqueI_.col(e) += k.g.branchI.cross(change);
      pairTorqueJ_.col(e) += k.g.branchJ.cross(-change);
    }
  };
  PackingConstraints& lists = constraintsByChunk_[chunk];
  for (const PackingConstraint& k : lists.pairs) hold(k, false);
  for (const PackingConstraint& k : lists.walls) hold(k, true);
  lists.pairs.clear();
  lists.walls.clear();
}

void PackingWorld::collectEnded() {
  for (std::vector<OverlapBeyondRadius>& found : beyondRadiusByThread_) {
    beyondRadius_.insert(beyondRadius_.end(), found.begin(), found.end());
    found.clear();
  }
  // In the same order for any thread count, as the log.
  std::sort(beyondRadius_.begin(), beyondRadius_.end(), [](const OverlapBeyondRadius& a, const OverlapBeyondRadius& b) {
    return std::tie(a.time, a.first, a.withWall, a.second) < std::tie(b.time, b.first, b.withWall, b.second);
  });
  std::vector<PackingEnded>& all = endedByThread_.front();
  for (std::size_t k = 1; k < endedByThread_.size(); ++k) {
    std::move(endedByThread_[k].begin(), endedByThread_[k].end(), std::back_inserter(all));
    endedByThread_[k].clear();
  }
  if (all.empty()) return;
  ended_ += static_cast<std::size_t>(std::count_if(all.begin(), all.end(), [](const PackingEnded& e) { return e.logged; }));
  // The thread count must not change the log: order by sphere, then pairs before walls, then partner.
  std::sort(all.begin(), all.end(), [](const PackingEnded& a, const PackingEnded& b) {
    return std::tie(a.i, a.wall, a.j) < std::tie(b.i, b.wall, b.j);
  });
  for (PackingEnded& e : all) {
    CollisionRecord& r = e.record;
    if (stillClosing(r)) stick(e);
    if (!e.logged) continue;
    r.first = spheres_[static_cast<std::size_t>(e.i)].id;
    r.second = e.wall ? walls_[static_cast<std::size_t>(e.j)].id : spheres_[static_cast<std::size_t>(e.j)].id;
    logRecord(r);
  }
  all.clear();
}

// A Def. 3 end with the pair still closing in (at most restTolerance of its speed at t_b): the
// remaining approach is stopped, in the order collectEnded gives, as World does at the end.
void PackingWorld::stick(PackingEnded& e) {
  const auto i = static_cast<Eigen::Index>(e.i), j = static_cast<Eigen::Index>(e.j);
  const double mi = spheres_[static_cast<std::size_t>(e.i)].mass;
  if (e.wall) {
    stopApproach(state_.velocity, i, -1, -walls_[static_cast<std::size_t>(e.j)].normal, e.record.normalVelocityEnd, mi,
                 0.0);
  } else {
    const ContactGeometry g = sphereSphere(state_.position.col(i), radius_[static_cast<std::size_t>(e.i)],
                                           state_.position.col(j), radius_[static_cast<std::size_t>(e.j)]);
    stopApproach(state_.velocity, i, j, g.normal, e.record.normalVelocityEnd, mi, spheres_[static_cast<std::size_t>(e.j)].mass);
  }
  e.record.normalVelocityEnd = 0;
}

void PackingWorld::logRecord(CollisionRecord& r) {
  r.id = static_cast<int>(++logged_);
  if (sink_)
    sink_->ended(r);
  else
    log_.push_back(r);
}

void PackingWorld::rebuildNeighbours() {
  NeighbourList before = neighbours_;
  neighbours_.build(state_.position, radius_, walls_);
  std::vector<StepContact> pairs(neighbours_.pairCount()), walls(neighbours_.wallPairCount());
  std::vector<StepHistory> pairHistories(neighbours_.pairCount()), wallHistories(neighbours_.wallPairCount());
  std::vector<std::uint8_t> pairStatus(neighbours_.pairCount(), Apart), wallStatus(neighbours_.wallPairCount(), Apart);
  std::vector<StepFriction> pairFrictions(sphereFriction_ ? neighbours_.pairCount() : 0),
      wallFrictions(wallFriction_ ? neighbours_.wallPairCount() : 0);
  const std::size_t pairLines = sphereLaw_->memoryLines, wallLines = wallLaw_->memoryLines;
  std::vector<MemoryLine> pairMemory(memoryLinesFor(*sphereLaw_, neighbours_.pairCount())),
      wallMemory(memoryLinesFor(*wallLaw_, neighbours_.wallPairCount()));
  const auto n = static_cast<Eigen::Index>(spheres_.size());
  FRACVIZ_OMP(omp parallel for schedule(static) num_threads(threads_))
  for (Eigen::Index ii = 0; ii < n; ++ii) {
    const auto i = static_cast<std::size_t>(ii);
    carry(Slots{pairStatus_, pairContacts_, pairHistories_, pairFrictions_, pairMemory_, pairLines}, before.first(i),
          before.first(i + 1), [&](std::size_t e) { return before.partner(e); },
          Slots{pairStatus, pairs, pairHistories, pairFrictions, pairMemory, pairLines}, neighbours_.first(i),
          neighbours_.first(i + 1), [&](std::size_t e) { return neighbours_.partner(e); });
    carry(Slots{wallStatus_, wallContacts_, wallHistories_, wallFrictions_, wallMemory_, wallLines}, before.firstWall(i),
          before.firstWall(i + 1), [&](std::size_t e) { return before.wall(e); },
          Slots{wallStatus, walls, wallHistories, wallFrictions, wallMemory, wallLines}, neighbours_.firstWall(i),
          neighbours_.firstWall(i + 1), [&](std::size_t e) { return neighbours_.wall(e); });
  }
  pairContacts_.swap(pairs);
  wallContacts_.swap(walls);
  pairHistories_.swap(pairHistories);
  wallHistories_.swap(wallHistories);
  pairMemory_.swap(pairMemory);
  wallMemory_.swap(wallMemory);
  pairStatus_.swap(pairStatus);
  wallStatus_.swap(wallStatus);
  pairFrictions_.swap(pairFrictions);
  wallFrictions_.swap(wallFrictions);
  sizeForces();
}

void PackingWorld::step() {
  const double h = settings_.timeStep;
  const bool friction = sphereFriction_ || wallFriction_;
  const Eigen::Index n = state_.position.cols();
  bool moved = false;
  FRACVIZ_OMP(omp parallel num_threads(threads_) reduction(|| : moved))
  {  // half kick and drift (velocity Verlet), and the list's check, in the sweep's blocks
    const auto [from, to] = blocks_.of(currentThread(), teamSize(), n);
    for (Eigen::Index i = from; i < to; ++i) {
      state_.velocity.col(i) += 0.5 * h * acceleration_.col(i);
      if (friction) state_.omega.col(i) += 0.5 * h * angularAcceleration_.col(i);
      state_.position.col(i) += h * state_.velocity.col(i);
      if (neighbours_.movedFar(i, state_.position.col(i))) moved = true;
    }
  }
  ++steps_;
  state_.t = startTime_ + static_cast<double>(steps_) * h;
  if (moved) rebuildNeighbours();
  const bool finite = computeAccelerations(true);
  collectEnded();
  if (!finite) {
    std::ostringstream msg;
    msg << "the velocities became non-finite at t = " << state_.t << " s";
    throw std::runtime_error(msg.str());
  }
  if (observer_) observer_(*this, CommitKind::Step);
}

void PackingWorld::advanceTo(double t) {
  const double tolerance = 1e-9 * settings_.timeStep;
  while (state_.t < t - tolerance) step();
}

// Every collision in progress, by sphere, its pairs before its walls: visit(i, e, partner, wall,
// geometry, d overlap / dt) with e its entry.
template <class Visit>
void PackingWorld::forEachCollision(Visit&& visit) const {
  const Eigen::Matrix3Xd& x = state_.position;
  const Eigen::Matrix3Xd& v = state_.velocity;
  for (std::size_t i = 0; i < spheres_.size(); ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    for (std::size_t e = neighbours_.first(i); e < neighbours_.first(i + 1); ++e) {
      if (pairStatus_[e] != Active) continue;
      const int j = neighbours_.partner(e);
      const ContactGeometry g = pairGeometry(static_cast<int>(i), j);
      visit(i, e, j, false, g, (Vec3(v.col(ii)) - Vec3(v.col(j))).dot(g.normal));
    }
    for (std::size_t e = neighbours_.firstWall(i); e < neighbours_.firstWall(i + 1); ++e) {
      if (wallStatus_[e] != Active) continue;
      const int w = neighbours_.wall(e);
      const Wall& wall = walls_[static_cast<std::size_t>(w)];
      visit(i, e, w, true, sphereWall(x.col(ii), radius_[i], wall), -Vec3(v.col(ii)).dot(wall.normal));
    }
  }
}

std::vector<OverlapBeyondRadius> PackingWorld::takeOverlapsBeyondRadius() { return std::exchange(beyondRadius_, {}); }

// The record of a collision in progress so far (no id, no end).
CollisionRecord PackingWorld::recordSoFar(std::size_t i, std::size_t e, int partner, bool wall) const {
  const double smaller = wall ? radius_[i] : std::min(radius_[i], radius_[static_cast<std::size_t>(partner)]);
  CollisionRecord r =
      recordOf(wall ? wallContacts_[e] : pairContacts_[e], wall ? wallHistories_[e] : pairHistories_[e], smaller);
  r.withWall = wall;
  r.first = spheres_[i].id;
  r.second = wall ? walls_[static_cast<std::size_t>(partner)].id : spheres_[static_cast<std::size_t>(partner)].id;
  return r;
}

void PackingWorld::finish() {
  forEachCollision([&](std::size_t i, std::size_t e, int partner, bool wall, const ContactGeometry& g, double rate) {
    CollisionRecord r = recordSoFar(i, e, partner, wall);
    closeUnfinished(r, g.overlap, rate);
    if (settings_.collisionLog) logRecord(r);
    (wall ? wallHistories_ : pairHistories_)[e].law.reset();
    (wall ? wallStatus_ : pairStatus_)[e] = Apart;
  });
}

const FixedStepMemory* PackingWorld::fixedStepMemory(bool wall) const { return (wall ? wallLaw_ : sphereLaw_)->fixedStep.get(); }

std::size_t PackingWorld::contactCount() const {
  return static_cast<std::size_t>(std::count(pairStatus_.begin(), pairStatus_.end(), Active));
}

std::size_t PackingWorld::wallContactCount() const {
  return static_cast<std::size_t>(std::count(wallStatus_.begin(), wallStatus_.end(), Active));
}

Vec3 PackingWorld::contactForce(int sphere) const {
  return spheres_[static_cast<std::size_t>(sphere)].mass * (Vec3(acceleration_.col(sphere)) - settings_.gravity);
}

Vec3 PackingWorld::contactTorque(int sphere) const {
  return spheres_[static_cast<std::size_t>(sphere)].inertia * Vec3(angularAcceleration_.col(sphere));
}

ContactGeometry PackingWorld::pairGeometry(int i, int j) const {
  return sphereSphere(state_.position.col(i), radius_[static_cast<std::size_t>(i)], state_.position.col(j),
                      radius_[static_cast<std::size_t>(j)]);
}

double PackingWorld::pairNormalVelocity(int i, int j) const {
  return (Vec3(state_.velocity.col(i)) - Vec3(state_.velocity.col(j))).dot(pairGeometry(i, j).normal);
}

std::vector<ContactView> PackingWorld::contacts() const {
  std::vector<ContactView> out;
  // Exactly: a dense packing's views are tens of MB, and growing the vector would hold one and a
  // half times that at its last reallocation.
  out.reserve(contactCount() + wallContactCount());
  forEachCollision([&](std::size_t i, std::size_t e, int partner, bool wall, const ContactGeometry& g, double rate) {
    const StepContact& c = wall ? wallContacts_[e] : pairContacts_[e];
    ContactView v;
    v.i = static_cast<int>(i);
    v.j = partner;
    v.record = recordSoFar(i, e, partner, wall);
    v.geometry = g;
    v.normalVelocity = rate;
    v.force = appliedForce((wall ? *wallLaw_ : *sphereLaw_).tension, g.overlap, c.raw);  // eq31, at the last step
    v.frame = ContactFrame::atBegin(g.normal);
    if (wall ? wallFriction_ : sphereFriction_) {
      const StepFriction& f = (wall ? wallFrictions_ : pairFrictions_)[e];
      v.tangentialForce = f.force;
      v.friction = f.state;
      if (f.state != FrictionState::None) v.frame = f.frame;
    }
    out.push_back(v);
  });
  return out;
}

namespace {
// Tags that mark the parts of a saved packing: a misaligned or foreign state fails where it starts.
constexpr std::uint32_t packingTag = 0x5041434B;  // "PACK"
constexpr std::uint32_t slotsTag = 0x534C4F54;    // "SLOT"
constexpr std::uint32_t endTag = 0x454E4421;      // "END!"
// 2: the fixed-step memories; 3: their kernels truncated (SumOfExponentials); 4: the friction fields
// in the engines' shared order (putFriction).
constexpr std::int64_t packingFormat = 4;
}  // namespace

// The slots that hold a state (Active or Residual), each with its entry and partner, so that
// restore() can check that the list it builds is the saved one.
void PackingWorld::saveSlots(StateWriter& out, bool wall) const {
  const std::vector<std::uint8_t>& status = wall ? wallStatus_ : pairStatus_;
  const std::vector<StepContact>& contacts = wall ? wallContacts_ : pairContacts_;
  const std::vector<StepHistory>& histories = wall ? wallHistories_ : pairHistories_;
  const std::vector<StepFriction>& frictions = wall ? wallFrictions_ : pairFrictions_;
  const FixedStepLaw& law = wall ? *wallLaw_ : *sphereLaw_;
  const std::vector<MemoryLine>& memory = wall ? wallMemory_ : pairMemory_;
  out.putTag(slotsTag);
  out.putSize(status.size());
  out.putSize(status.size() - static_cast<std::size_t>(std::count(status.begin(), status.end(), Apart)));
  for (std::size_t e = 0; e < status.size(); ++e) {
    if (status[e] == Apart) continue;
    out.putSize(e);
    out.putInt(wall ? neighbours_.wall(e) : neighbours_.partner(e));
    saveStepContact(out, status[e], contacts[e], histories[e], law,
                    status[e] == Active ? memoryRecord(memory, law, e) : nullptr);
    if (frictions.empty()) continue;
    putStepFriction(out, frictions[e]);
  }
}

void PackingWorld::restoreSlots(StateReader& in, bool wall) {
  std::vector<std::uint8_t>& status = wall ? wallStatus_ : pairStatus_;
  std::vector<StepContact>& contacts = wall ? wallContacts_ : pairContacts_;
  std::vector<StepHistory>& histories = wall ? wallHistories_ : pairHistories_;
  std::vector<StepFriction>& frictions = wall ? wallFrictions_ : pairFrictions_;
  std::vector<MemoryLine>& memory = wall ? wallMemory_ : pairMemory_;
  const FixedStepLaw& law = wall ? *wallLaw_ : *sphereLaw_;
  const std::size_t entries = wall ? neighbours_.wallPairCount() : neighbours_.pairCount();
  in.expectTag(slotsTag, wall ? "the sphere-wall contacts" : "the sphere-sphere contacts");
  // The table's size, not a length of what follows: most of its entries are apart and not saved.
  if (in.getCount() != entries)
    throw StateArchiveError("the neighbour list built from the checkpoint's positions differs from the saved one");
  status.assign(entries, Apart);
  contacts.assign(entries, StepContact{});
  histories.clear();
  histories.resize(entries);
  if (wall ? wallFriction_ : sphereFriction_) frictions.assign(entries, StepFriction{});
  memory.assign(memoryLinesFor(law, entries), MemoryLine{});
  for (std::size_t k = in.getSize(); k-- > 0;) {
    const std::size_t e = in.getIndex(entries, wall ? "a sphere-wall contact slot" : "a sphere-sphere contact slot");
    const std::int64_t partner = in.getInt();
    if (partner != (wall ? neighbours_.wall(e) : neighbours_.partner(e)))
      throw StateArchiveError("the neighbour list built from the checkpoint's positions differs from the saved one");
    restoreStepContact(in, status[e], contacts[e], histories[e], law, memoryRecord(memory, law, e));
    if (frictions.empty()) continue;
    frictions[e] = getStepFriction(in);
  }
}

void PackingWorld::save(StateWriter& out) const {
  putHeader(out, packingTag, packingFormat, spheres_.size(), walls_.size());
  out.putDouble(state_.t);
  out.putDouble(startTime_);
  out.putCount(steps_);
  out.putCount(ended_);
  for (const Eigen::Matrix3Xd* m :
       {&state_.position, &state_.velocity, &state_.omega, &acceleration_, &angularAcceleration_, &neighbours_.builtAt()})
    out.putMatrix(*m);
  out.putSize(log_.size());
  for (const CollisionRecord& r : log_) putRecord(out, r);
  saveSlots(out, false);
  saveSlots(out, true);
  out.putTag(endTag);
}

void PackingWorld::restore(StateReader& in) {
  expectHeader(in, packingTag, "a saved packing", packingFormat, spheres_.size(), walls_.size());
  MotionState state;
  state.t = in.getDouble();
  const double startTime = in.getDouble();
  const std::uintmax_t steps = in.getCount(), ended = in.getCount();
  Eigen::Matrix3Xd acceleration, angularAcceleration, built;
  for (Eigen::Matrix3Xd* m : {&state.position, &state.velocity, &state.omega, &acceleration, &angularAcceleration, &built})
    *m = getSphereMatrix(in, spheres_.size());
  CollisionLog log(in.getSize());
  for (CollisionRecord& r : log) r = getRecord(in);
  neighbours_.build(built, radius_, walls_);
  restoreSlots(in, false);
  restoreSlots(in, true);
  in.expectTag(endTag, "the end of the saved packing");
  state_ = std::move(state);
  acceleration_ = std::move(acceleration);
  angularAcceleration_ = std::move(angularAcceleration);
  startTime_ = startTime;
  steps_ = static_cast<std::size_t>(steps);
  ended_ = static_cast<std::size_t>(ended);
  log_ = std::move(log);
  logged_ = settings_.collisionLog ? ended_ : 0;  // before finish(), every collision that ended was logged
  // Every entry not apart is written at the next step; the apart ones hold zero, as in the run.
  sizeForces();
}

double PackingWorld::kineticEnergy() const { return fracviz::kineticEnergy(spheres_, state_); }

Vec3 PackingWorld::momentum() const { return fracviz::momentum(spheres_, state_); }

}  // namespace fracviz
