// A perceived support surface (Sec. II) as a solid the planners can stand on and collide with:
// the box whose top face is the smallest rectangle around the surface's boundary in its plane
// (rotating calipers over the convex hull), reaching down to a given height. A staircase's
// treads become its steps, risers included; a non-convex surface is over-covered by its
// rectangle (the step planner places feet on the polygon itself, not on this box).
#pragma once

#include <string>
#include <vector>

#include "mc/collision/collision_checker.hpp"

namespace mc {

struct SupportSolidOptions {
  double bottom_z = 0;          // [m] world height the solid reaches down to
  double min_thickness = 0.02;  // [m] at least this thick below its top face
  double max_tilt = 0.6;        // [rad] a steeper normal is no support: refused
};

// The box under the polygon `boundary` (world frame, >= 3 points, on the plane through
// `centroid` with unit `normal`, pointing up). Returns an empty string, or why the surface makes
// no solid (too few points, a degenerate polygon, a normal not pointing up).
std::string support_solid(const std::vector<Vec3>& boundary, const Vec3& centroid, const Vec3& normal,
                          const SupportSolidOptions& options, Obstacle& out);

// The smallest-area rectangle around 2D points (rotating calipers over their convex hull):
// centre, unit axis of the first side, and the two side lengths. False for fewer than 3 points
// or points on a line.
bool min_area_rectangle(const std::vector<Eigen::Vector2d>& points, Eigen::Vector2d& centre, Eigen::Vector2d& axis,
                        Eigen::Vector2d& sides);

}  // namespace mc
