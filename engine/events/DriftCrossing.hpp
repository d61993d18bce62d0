#pragma once
// Per-contact event location inside one velocity-Verlet step (engine/packing/PackingWorld.hpp). Between
// its two half kicks a step drifts every sphere on a straight line at its half-step velocity, so a
// pair's separation inside the step is known exactly from the pair alone: d(s) = d - s u, s the time
// before the step's end, d = x_j - x_i at the end, u = v_j - v_i. Where the distance |d(s)| crosses
// `reach` (r_i + r_j less a reference overlap) is the root of a quadratic; no other sphere and no
// re-step of the system is involved. This is what makes an event cost O(1) instead of O(N).
#include "engine/core/Body.hpp"

namespace fracviz {

// The time s in [0, h] before the step's end at which |d - s u| = reach: the latest crossing, for a
// pair inside reach at the end that was outside at the start (a begin), or outside at the end that
// was inside at the start (an overlap that closed, eq24). Clamped to [0, h] against rounding.
double pairCrossing(const Vec3& d, const Vec3& u, double reach, double h);

// The same for a sphere and a plane wall: `overlap` at the end (r - distance, less the reference),
// `rate` its constant d overlap / dt during the drift; the latest s in [0, h] where overlap - s rate = 0.
double wallCrossing(double overlap, double rate, double h);

// Where a quantity sampled at the step's start (`before`) and end (`after`) of opposite signs is zero,
// by linear interpolation: the time s before the end, in [0, h] (eq25's R = 0 between two steps).
double interpolatedCrossing(double before, double after, double h);

}  // namespace fracviz
