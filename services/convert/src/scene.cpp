#include "mc/convert/scene.hpp"

#include "mc/convert/geometry.hpp"

namespace mc::convert {

std::vector<Obstacle> to_obstacles(const scene_t& m) {
  std::vector<Obstacle> out;
  for (const auto& s : m.shapes) {
    Obstacle o;
    o.name = s.name;
    o.pose = to_pose(s.pose);
    switch (s.type) {
      case shape_t::BOX: o.type = Obstacle::Type::kBox, o.size = Vec3(s.size[0], s.size[1], s.size[2]); break;
      case shape_t::CYLINDER: o.type = Obstacle::Type::kCylinder, o.size = Vec3(s.size[0], s.size[0], s.size[2]); break;
      default: o.type = Obstacle::Type::kSphere, o.size = Vec3::Constant(s.size[0]); break;
    }
    out.push_back(o);
  }
  return out;
}

const shape_t* find_shape(const scene_t& m, const std::string& name) {
  for (const auto& s : m.shapes)
    if (s.name == name) return &s;
  return nullptr;
}

}  // namespace mc::convert
