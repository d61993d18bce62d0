#pragma once
// The paper's Fig. 6: the 3D trajectories of the five particles, one panel per variant (strong
// repulsion a = 0.01, weak repulsion a = 0.97) side by side under one camera, drawn from each
// variant's particles.csv (docs/scenes.md, "output.particles") with the radii of its scene.json.
#include "render/FigureRequest.hpp"

namespace fracviz::render {

// Draws request.png (request.width x request.height): per variant a panel titled with its name,
// a tube along every sphere's centre path, a translucent sphere of the true radius at the start,
// an opaque one at the end, the id next to the start, cube axes in metres; the same colour per
// id and the same camera in every panel. Writes request.csv (`variant,id,time,x,y,z`, every point
// drawn, shortest round-trip numbers). Both files under a temporary name, then renamed.
// Throws std::runtime_error naming the file when a variant's data is missing or inconsistent.
void drawTrajectories(const FigureRequest& request);

}  // namespace fracviz::render
