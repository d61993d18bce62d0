#pragma once
// What a scene gives both engines about its contacts: the normal law and the friction of the
// sphere-sphere and of the sphere-wall contacts.
#include "engine/friction/Friction.hpp"
#include "engine/laws/NormalLaw.hpp"

#include <memory>

namespace fracviz {

struct Interactions {
  std::shared_ptr<const NormalLaw> spheres;  // sphere-sphere
  std::shared_ptr<const NormalLaw> walls;    // sphere-wall
  FrictionParameters sphereFriction{};       // default: frictionless
  FrictionParameters wallFriction{};
};

}  // namespace fracviz
