#include "map_terrain.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "mc/collision/support_solid.hpp"
#include "mc/convert/geometry.hpp"
#include "mc/convert/scene.hpp"

namespace mc {

namespace {

shape_t box_shape(const std::string& name, const Obstacle& o, double friction) {
  shape_t s{};
  s.name = name;
  s.type = shape_t::BOX;
  s.pose = convert::to_msg(o.pose);
  for (int k = 0; k < 3; ++k) s.size[k] = o.size[k];
  s.friction = friction;
  return s;
}

Vec3 vec(const double* v) {
  return Vec3(v[0], v[1], v[2]);
}

}  // namespace

void terrain_from_map(const surface_map_t& map, const scene_t& scene, const std::vector<Pose>& soles,
                      const MapTerrainOptions& o, scene_t& out, std::vector<std::string>& notes) {
  out = scene_t{};
  out.utime = map.utime;
  out.name = scene.name;  // the task file is the scene's
  notes.clear();
  double lowest = 1e300;
  for (const auto& s : map.surfaces) lowest = std::min(lowest, s.centroid[2]);
  for (const Pose& sole : soles) lowest = std::min(lowest, sole.p.z());
  SupportSolidOptions solid;
  solid.bottom_z = lowest - o.floor_thickness;
  for (const auto& s : map.surfaces) {
    const std::string name = "surface_" + std::to_string(s.id);
    std::vector<Vec3> boundary;
    boundary.reserve(s.boundary.size());
    for (const auto& p : s.boundary) boundary.push_back(vec(p.data()));
    Vec3 centroid = vec(s.centroid);
    const Vec3 normal = vec(s.normal);
    for (const Pose& sole : soles) {
      if (!(normal.z() > 0.5)) break;
      // the plane's height under the sole, and the boundary's horizontal distance to it
      const double plane_z = centroid.z() - (normal.head<2>().dot(sole.p.head<2>() - centroid.head<2>())) / normal.z();
      double near = 1e300;
      for (const Vec3& b : boundary) near = std::min(near, (b - sole.p).head<2>().norm());
      if (std::fabs(plane_z - sole.p.z()) > o.snap_height || near > o.snap_distance) continue;
      const Vec3 shift(0, 0, sole.p.z() - plane_z);
      centroid += shift;
      for (Vec3& b : boundary) b += shift;
      break;
    }
    Obstacle box;
    if (const std::string why = support_solid(boundary, centroid, normal, solid, box); !why.empty()) {
      notes.push_back(name + ": " + why);
      continue;
    }
    out.shapes.push_back(box_shape(name, box, o.friction));
  }
  for (size_t k = 0; k < soles.size(); ++k) {
    Obstacle patch;
    const Pose& sole = soles[k];
    const Eigen::Vector2d lo = o.sole_min.array() - o.sole_patch_margin, hi = o.sole_max.array() + o.sole_patch_margin;
    patch.pose.R = sole.R;
    patch.pose.p =
        sole.p + sole.R * Vec3(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), -0.5 * o.sole_patch_thickness);
    patch.size = Vec3(hi.x() - lo.x(), hi.y() - lo.y(), o.sole_patch_thickness);
    out.shapes.push_back(box_shape("under_sole_" + std::to_string(k), patch, o.friction));
  }
  for (const shape_t& s : scene.shapes)
    if (s.graspable || std::find(o.affordances.begin(), o.affordances.end(), s.name) != o.affordances.end())
      out.shapes.push_back(s);
  out.num_shapes = static_cast<int32_t>(out.shapes.size());
}

}  // namespace mc
