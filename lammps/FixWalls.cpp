#include "lammps/FixWalls.hpp"

#include "engine/contact/CollisionOutcome.hpp"
#include "engine/contact/ContactLifecycle.hpp"
#include "engine/contact/FixedStepContact.hpp"
#include "engine/core/ContactGeometry.hpp"
#include "engine/core/NumberText.hpp"
#include "lammps/FixContactHistory.hpp"
#include "lammps/InputNumber.hpp"
#include "lammps/LammpsMessages.hpp"
#include "lammps/PairFractional.hpp"

#include <atom.h>
#include <force.h>
#include <update.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace fracviz::lammps {

namespace {

Vec3 vec(const double* p) { return Vec3(p[0], p[1], p[2]); }

}  // namespace

FixWalls::FixWalls(LAMMPS_NS::LAMMPS* instance, int narg, char** arg) : Fix(instance, narg, arg) {
  const std::string command = std::string("fix ") + style;
  if (!force->pair || !dynamic_cast<PairFractional*>(force->pair))
    failAll(error, command + " needs pair_style fractional, defined before it");
  int k = 3;
  while (k < narg && std::string(arg[k]) == "wall") {
    if (k + 7 >= narg) failAll(error, command + ": wall takes WALLID px py pz nx ny nz");
    Wall w;
    const std::string given = arg[k + 1];
    w.id = static_cast<int>(inputNumber(error, command + " wall id", arg[k + 1]));
    const std::string where = command + " wall " + given;
    for (int c = 0; c < 3; ++c) {
      w.point[c] = inputNumber(error, where + " point", arg[k + 2 + c]);
      w.normal[c] = inputNumber(error, where + " normal", arg[k + 5 + c]);
    }
    if (!(w.normal.norm() > 0)) failAll(error, where + ": the normal must not be zero");
    w.normal.normalize();
    walls_.push_back(w);
    k += 8;
  }
  if (walls_.empty()) failAll(error, command + ": no wall given (wall WALLID px py pz nx ny nz ...)");
  slotOfWall_.assign(walls_.size(), -1);
  if (k >= narg || std::string(arg[k]) != "law")
    failAll(error, command + ": after the walls, law LAW name value ... (" + std::string(k < narg ? arg[k] : "nothing") +
                       " given)");
  law_ = pair().addLaw(command, narg - k - 1, arg + k + 1);
}

int FixWalls::setmask() { return LAMMPS_NS::FixConst::POST_FORCE; }

void FixWalls::init() {
  if (!force->pair || !dynamic_cast<PairFractional*>(force->pair))
    failAll(error, std::string("fix ") + style + " needs pair_style fractional");
  pair().setWalls(this);
}

PairFractional& FixWalls::pair() const { return *static_cast<PairFractional*>(force->pair); }

void FixWalls::setup(int vflag) { post_force(vflag); }

void FixWalls::post_force(int) {
  PairFractional& p = pair();
  FixContactHistory& history = p.history();
  const FixedStepLaw& law = p.law(law_);
  const FrictionParameters& friction = p.friction(law_);
  double** x = atom->x;
  double** v = atom->v;
  double** f = atom->f;
  double** omega = atom->omega;
  const double* radius = atom->radius;
  const double* mass = atom->rmass;
  const int* mask = atom->mask;
  const double h = update->dt, t = p.timeAt(update->ntimestep);
  const bool admitting = !admitted_;
  admitted_ = true;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    const Vec3 xi = vec(x[i]), vi = vec(v[i]);
    const double ri = radius[i];
    // A sphere that touches no wall now and touched none at the last step (its drift back over the
    // step, with a margin far above its rounding) holds no wall collision: each slot it had was made
    // apart when it left. Its slots, scattered on the heap, are then not read. At a run's setup
    // there is no last step: every sphere is looked at.
    bool near = update->setupflag != 0;
    for (std::size_t k = 0; k < walls_.size() && !near; ++k) {
      const double overlap = ri - walls_[k].distance(xi);
      near = overlap > 0 || overlap + h * vi.dot(walls_[k].normal) > -1e-12 * ri;
    }
    if (!near) continue;
    AtomContacts& slots = history.of(i);
    // The sphere's wall slots by wall, in one pass over its slots.
    std::fill(slotOfWall_.begin(), slotOfWall_.end(), -1);
    for (std::size_t k = 0; k < slots.size(); ++k)
      if (isWall(slots[k])) slotOfWall_[static_cast<std::size_t>(-slots[k].partner - 1)] = static_cast<int>(k);
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      const Wall& wall = walls_[k];
      const LAMMPS_NS::tagint partner = -static_cast<LAMMPS_NS::tagint>(k + 1);
      const double overlap = ri - wall.distance(xi);
      ContactSlot* slot = slotOfWall_[k] < 0 ? nullptr : &slots[static_cast<std::size_t>(slotOfWall_[k])];
      if (overlap <= 0 && (!slot || slot->status != Active)) {
        if (slot && slot->status == Residual) slot->status = Apart;
        continue;
      }
      if (!slot) {
        slot = &addSlot(slots, partner, law_, law, friction.enabled());
        if (admitting)
          p.admitAtStart(*slot, overlap, ri, t, std::string("fix ") + style, [&] {
            return "sphere " + std::to_string(atom->tag[i]) + " and wall " + std::to_string(wall.id);
          });
      }
      const double rate = -vi.dot(wall.normal);
      const bool again = slot->steppedAt == update->ntimestep;
      const double R = stepSlot(
          *slot, law, update->ntimestep, overlap, rate, t, h, p.decayThreshold(), ri,
          [&](double reference) { return wallCrossing(overlap - reference, rate, h); },
          [&](CollisionRecord& record) {
            record.withWall = true;
            record.first = static_cast<int>(atom->tag[i]);
            record.second = wall.id;
            if (stillClosing(record)) {
              p.addStick(i, -1, approachImpulse(-wall.normal, record.normalVelocityEnd, mass[i], 0.0));
              record.normalVelocityEnd = 0;
            }
            if (!p.logging()) return;
            const ContactGeometry g = sphereWall(xi, ri, wall);
            const Vec3 wi = vec(omega[i]);
            record.outcome = classifyOutcome(record.end, g, relativeVelocity(g, vi, wi, Vec3::Zero(), Vec3::Zero()), wi,
                                             Vec3::Zero(), ri, record.normalVelocityBegin);
            p.logEnded(record);
          },
          [&](double deepest) {
            p.overlapBeyondRadius("sphere " + std::to_string(atom->tag[i]) + " and wall " + std::to_string(wall.id) +
                                  " overlap by " + formatNumber(deepest) + " m at t = " + formatNumber(t) +
                                  " s, past the sphere's radius");
          });
      for (int c = 0; c < 3; ++c) f[i][c] += R * wall.normal[c];  // the wall's normal points into free space
      if (slot->friction()) p.stepFriction(*slot, friction, i, -1, &wall, nullptr, 0.0, R, again);
    }
  }
}

std::vector<CollisionRecord> FixWalls::unfinished() {
  std::vector<CollisionRecord> out;
  FixContactHistory& history = pair().history();
  for (int i = 0; i < atom->nlocal; ++i)
    for (const ContactSlot& s : history.of(i)) {
      if (s.status != Active || !isWall(s)) continue;
      const auto k = static_cast<std::size_t>(-s.partner - 1);
      CollisionRecord r = recordOf(s.contact, s.history, atom->radius[i]);
      closeUnfinished(r, s.overlap, s.rate);
      r.withWall = true;
      r.first = static_cast<int>(atom->tag[i]);
      r.second = k < walls_.size() ? walls_[k].id : 0;
      out.push_back(r);
    }
  return out;
}

}  // namespace fracviz::lammps
