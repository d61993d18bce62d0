#pragma once
// The standard plots of any run scene (docs/figures.md, "Standard plots"), for any number of
// variants, each variant one colour:
//   energy          kinetic energy against time (total solid, rotational dashed; run.h5), and
//                   the change of kinetic + gravitational energy since t = 0
//   contacts        collisions in progress against time (all solid, with walls dashed;
//                   collisions.csv), exact: a step at every begin and end
//   collision_rate  collisions begun (solid) and ended (dashed) per second, in collisionRateBins
//                   bins over the run
#include "render/FigureRequest.hpp"

#include <cstddef>

namespace fracviz::render {

inline constexpr std::size_t collisionRateBins = 50;

void drawEnergy(const FigureRequest& request);
void drawContacts(const FigureRequest& request);
void drawCollisionRate(const FigureRequest& request);

}  // namespace fracviz::render
