// The step tests' own point-in-polygon test, independent of SupportIndex's half planes and
// crossing number: the winding number of a horizontal point about a polygon.
#pragma once

#include <cmath>
#include <vector>

#include "mc/model/spatial.hpp"

namespace mc::test {

inline bool winding_inside(const std::vector<Vec3>& poly, double x, double y) {
  double angle = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec3& a = poly[i];
    const Vec3& b = poly[(i + 1) % poly.size()];
    angle += std::atan2((a.x() - x) * (b.y() - y) - (a.y() - y) * (b.x() - x),
                        (a.x() - x) * (b.x() - x) + (a.y() - y) * (b.y() - y));
  }
  return std::fabs(angle) > 3.14159265358979323846;
}

}  // namespace mc::test
