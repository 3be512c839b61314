#include "mc/collision/support_solid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mc {

namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Andrew's monotone chain: the convex hull, counter-clockwise, no collinear points.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(),
            [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k > 1 ? k - 1 : k);
  return h;
}

}  // namespace

bool min_area_rectangle(const std::vector<Eigen::Vector2d>& points, Eigen::Vector2d& centre, Eigen::Vector2d& axis,
                        Eigen::Vector2d& sides) {
  if (points.size() < 3) return false;
  const std::vector<Eigen::Vector2d> hull = convex_hull(points);
  if (hull.size() < 3) return false;
  double best = std::numeric_limits<double>::infinity();
  // The smallest rectangle has a side on an edge of the hull: try each edge's direction.
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % hull.size()] - hull[i];
    if (e.norm() < 1e-12) continue;
    const Eigen::Vector2d a = e.normalized(), b(-a.y(), a.x());
    double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
    for (const auto& q : hull) {
      a0 = std::min(a0, q.dot(a)), a1 = std::max(a1, q.dot(a));
      b0 = std::min(b0, q.dot(b)), b1 = std::max(b1, q.dot(b));
    }
    const double area = (a1 - a0) * (b1 - b0);
    if (area < best) {
      best = area;
      axis = a;
      sides = Eigen::Vector2d(a1 - a0, b1 - b0);
      centre = 0.5 * (a0 + a1) * a + 0.5 * (b0 + b1) * b;
    }
  }
  return std::isfinite(best) && best > 0;
}

std::string support_solid(const std::vector<Vec3>& boundary, const Vec3& centroid, const Vec3& normal,
                          const SupportSolidOptions& o, Obstacle& out) {
  if (boundary.size() < 3) return "a boundary of " + std::to_string(boundary.size()) + " points";
  if (!(std::fabs(normal.norm() - 1) < 1e-3)) return "its normal is not a unit vector";
  const Vec3 n = normal.normalized();
  if (!(std::acos(std::clamp(n.z(), -1.0, 1.0)) <= o.max_tilt)) return "its normal is too steep to stand on";
  // In-plane axes: e1 is world x projected onto the plane (or y when x is almost the normal).
  Vec3 e1 = Vec3::UnitX() - n.x() * n;
  if (e1.norm() < 1e-3) e1 = Vec3::UnitY() - n.y() * n;
  e1.normalize();
  const Vec3 e2 = n.cross(e1);
  std::vector<Eigen::Vector2d> flat;
  flat.reserve(boundary.size());
  for (const Vec3& p : boundary) flat.emplace_back((p - centroid).dot(e1), (p - centroid).dot(e2));
  Eigen::Vector2d c, a, sides;
  if (!min_area_rectangle(flat, c, a, sides)) return "its boundary is degenerate (on a line)";
  const Vec3 top = centroid + c.x() * e1 + c.y() * e2;
  const Vec3 ax = (a.x() * e1 + a.y() * e2).normalized();
  // Down to bottom_z, measured along the normal from the top face's centre.
  const double thickness = std::max(o.min_thickness, (top.z() - o.bottom_z) / n.z());
  out.type = Obstacle::Type::kBox;
  out.pose.R.col(0) = ax;
  out.pose.R.col(1) = n.cross(ax);
  out.pose.R.col(2) = n;
  out.pose.p = top - 0.5 * thickness * n;
  out.size = Vec3(sides.x(), sides.y(), thickness);
  return "";
}

}  // namespace mc
