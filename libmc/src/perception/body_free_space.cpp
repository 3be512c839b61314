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
      for (Vec3& p : s.boundary) {
        if (p.x() <= x0 || p.x() >= x1 || p.y() <= y0 || p.y() >= y1) continue;
        // out through the nearest side
        const double d[4] = {p.x() - x0, x1 - p.x(), p.y() - y0, y1 - p.y()};
        const int k = static_cast<int>(std::min_element(d, d + 4) - d);
        if (k == 0) p.x() = x0;
        if (k == 1) p.x() = x1;
        if (k == 2) p.y() = y0;
        if (k == 3) p.y() = y1;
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
