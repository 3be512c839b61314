// A simulator scene's shapes as the collision checker's obstacles (tests and benchmarks).
#pragma once

#include <vector>

#include "mc/collision/collision_checker.hpp"
#include "scene.hpp"

namespace mc::testing {

inline std::vector<Obstacle> scene_obstacles(const Scene& scene) {
  std::vector<Obstacle> out;
  for (const auto& s : scene.shapes) {
    Obstacle o;
    o.name = s.name, o.pose = s.pose, o.size = s.size;
    o.type = s.type == SceneShape::Type::kBox ? Obstacle::Type::kBox : Obstacle::Type::kCylinder;
    out.push_back(o);
  }
  return out;
}

}  // namespace mc::testing
