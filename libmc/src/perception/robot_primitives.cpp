#include "mc/perception/robot_primitives.hpp"

#include <cmath>

namespace mc {

void robot_primitives(const Model& model, const Data& data, int first_id, double padding,
                      std::vector<RenderPrimitive>& out) {
  for (size_t i = 0; i < model.collisions.size(); ++i) {
    const CollisionShape& s = model.collisions[i];
    RenderPrimitive p;
    p.pose = data.body[s.body] * s.placement;
    p.id = first_id + static_cast<int>(i);
    switch (s.type) {
      case CollisionShape::Type::kBox:
        p.type = RenderPrimitive::Type::kBox;
        p.size = s.size + Vec3::Constant(2 * padding);
        break;
      case CollisionShape::Type::kCylinder:
        p.type = RenderPrimitive::Type::kCylinder;
        p.size = Vec3(s.size.x() + padding, s.size.y() + padding, s.size.z() + 2 * padding);
        break;
      case CollisionShape::Type::kSphere:
        p.type = RenderPrimitive::Type::kSphere;
        p.size = s.size + Vec3::Constant(padding);
        break;
      case CollisionShape::Type::kConvex:  // its bounding box: a mesh link masks and occludes a little more
        p.type = RenderPrimitive::Type::kBox;
        p.pose.p = p.pose * (0.5 * (s.hull->box_min + s.hull->box_max));
        p.size = s.size + Vec3::Constant(2 * padding);
        break;
    }
    out.push_back(p);
  }
}

bool contains(const RenderPrimitive& p, const Vec3& point, double padding) {
  const Vec3 q = p.pose.R.transpose() * (point - p.pose.p);
  switch (p.type) {
    case RenderPrimitive::Type::kBox:
      return std::fabs(q.x()) <= 0.5 * p.size.x() + padding && std::fabs(q.y()) <= 0.5 * p.size.y() + padding &&
             std::fabs(q.z()) <= 0.5 * p.size.z() + padding;
    case RenderPrimitive::Type::kCylinder:
      return std::hypot(q.x(), q.y()) <= p.size.x() + padding && std::fabs(q.z()) <= 0.5 * p.size.z() + padding;
    case RenderPrimitive::Type::kSphere: return q.norm() <= p.size.x() + padding;
  }
  return false;
}

}  // namespace mc
