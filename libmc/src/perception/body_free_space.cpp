#include "mc/perception/body_free_space.hpp"

#include <algorithm>
#include <cmath>

namespace mc {
namespace {

struct Footprint {
  double x0, x1, y0, y1, z0;  // world bounding box in x, y; its lowest z
};

Footprint footprint(const RenderPrimitive& p) {
  Vec3 half;
  switch (p.type) {
    case RenderPrimitive::Type::kBox: half = 0.5 * p.size; break;
    case RenderPrimitive::Type::kCylinder: half = Vec3(p.size.x(), p.size.x(), 0.5 * p.size.z()); break;
    default: half = Vec3::Constant(p.size.x());
  }
  const Vec3 e = p.pose.R.cwiseAbs() * half;  // the rotated box's extents (a cylinder's box)
  return {p.pose.p.x() - e.x(), p.pose.p.x() + e.x(), p.pose.p.y() - e.y(), p.pose.p.y() + e.y(), p.pose.p.z() - e.z()};
}

// z of the surface's plane at (x, y)
double plane_z(const MapSurface& s, double x, double y) {
  const Vec3& n = s.normal;
  return s.centroid.z() - (n.x() * (x - s.centroid.x()) + n.y() * (y - s.centroid.y())) / n.z();
}

double area_from_above(const std::vector<Vec3>& poly, const Vec3& n) {
  double a = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Vec3& p = poly[i];
    const Vec3& q = poly[(i + 1) % poly.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return std::fabs(0.5 * a / n.z());  // the plane's area from its projection
}

}  // namespace

int clip_surfaces_to_body(std::vector<MapSurface>& surfaces, const std::vector<RenderPrimitive>& body,
                          const BodyClipParams& params) {
  int moved = 0;
  std::vector<Footprint> feet;
  feet.reserve(body.size());
  for (const RenderPrimitive& p : body) feet.push_back(footprint(p));
  for (MapSurface& s : surfaces) {
    if (!(std::fabs(s.normal.z()) > 0.5) || s.boundary.size() < 3) continue;  // walls are no solids' tops
    bool changed = false;
    for (const Footprint& f : feet) {
      const double cx = 0.5 * (f.x0 + f.x1), cy = 0.5 * (f.y0 + f.y1);
      if (f.z0 > plane_z(s, cx, cy) - params.below) continue;  // on the surface or above it
      const double x0 = f.x0 - params.margin, x1 = f.x1 + params.margin;
      const double y0 = f.y0 - params.margin, y1 = f.y1 + params.margin;
      const bool overlaps = std::any_of(s.boundary.begin(), s.boundary.end(), [&](const Vec3& p) {
        return p.x() > x0 && p.x() < x1 && p.y() > y0 && p.y() < y1;
      });
      if (!overlaps) continue;
      // The cut through the side of the footprint that moves the boundary least: the surface
      // then ends at that side along its whole length, as the top of the planners' box does.
      // Sides: keep x >= x1, x <= x0, y >= y1, y <= y0.
      double cost[4] = {0, 0, 0, 0};
      for (const Vec3& p : s.boundary) {
        cost[0] += std::max(0.0, x1 - p.x());
        cost[1] += std::max(0.0, p.x() - x0);
        cost[2] += std::max(0.0, y1 - p.y());
        cost[3] += std::max(0.0, p.y() - y0);
      }
      const int k = static_cast<int>(std::min_element(cost, cost + 4) - cost);
      for (Vec3& p : s.boundary) {
        double& c = k < 2 ? p.x() : p.y();
        const double limit = k == 0 ? x1 : k == 1 ? x0 : k == 2 ? y1 : y0;
        if ((k % 2 == 0 && c >= limit) || (k % 2 == 1 && c <= limit)) continue;
        c = limit;
        p.z() = plane_z(s, p.x(), p.y());
        ++moved;
        changed = true;
      }
    }
    if (changed) s.area = area_from_above(s.boundary, s.normal);
  }
  return moved;
}

}  // namespace mc
