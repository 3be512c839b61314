// The convex hull of a point set (through qhull), the collision geometry made of a mesh.
// Planner, controller checks and simulator see a mesh link as this hull.
#pragma once

#include <array>
#include <stdexcept>
#include <vector>

#include "mc/model/spatial.hpp"

namespace mc {

struct ConvexHull {
  std::vector<Vec3> vertices;                           // the hull's vertices only (interior points dropped)
  std::vector<std::array<int, 3>> triangles;            // faces, counter-clockwise seen from outside
  Vec3 box_min = Vec3::Zero(), box_max = Vec3::Zero();  // axis-aligned bounds in the hull's frame
  double radius = 0;                                    // largest |vertex|: a bounding sphere about the origin
};

class DegenerateHull : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Throws DegenerateHull when the points span no volume (fewer than 4, all on a plane or a
// line, or not finite), naming why.
ConvexHull convex_hull(const std::vector<Vec3>& points);

}  // namespace mc
