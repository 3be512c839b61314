// scene_t -> the obstacles of the collision checker.
#pragma once

#include <vector>

#include "mc/collision/collision_checker.hpp"
#include "mc/scene_t.hpp"

namespace mc::convert {

std::vector<Obstacle> to_obstacles(const scene_t& m);
// The shape of that name, nullptr when there is none.
const shape_t* find_shape(const scene_t& m, const std::string& name);

}  // namespace mc::convert
