// The robot's collision shapes as render primitives at a configuration (after forward kinematics):
// what the head camera sees of the robot itself, and what the mapper filters out.
#pragma once

#include <vector>

#include "mc/model/data.hpp"
#include "mc/perception/depth_renderer.hpp"

namespace mc {

// One primitive per collision shape, appended to `out` (a scene's primitives may come first);
// its id is first_id + the shape's index in Model::collisions.
// `padding` [m] inflates every shape (a self filter wants a margin).
void robot_primitives(const Model& model, const Data& data, int first_id, double padding,
                      std::vector<RenderPrimitive>& out);

// Is the world point inside the primitive inflated by `padding` [m]? (The self filter.)
bool contains(const RenderPrimitive& primitive, const Vec3& point, double padding = 0.0);

}  // namespace mc
