#include "mc/steps/support_index.hpp"

#include "mc/collision/support_solid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace mc {

std::string Footprint::check() const {
  std::ostringstream e;
  if (!(length > 0 && width > 0))
    e << "the sole's length and width must be > 0 (the robot's sole, from its config)";
  else if (!(margin >= 0))
    e << "the footprint margin must be >= 0";
  return e.str();
}

SupportIndex::SupportIndex(const std::vector<StepSurface>& in, double max_tilt, double cell, double headroom,
                           double clearance)
    : cell_(cell), headroom_(headroom), clearance_(clearance) {
  const double cos_tilt = std::cos(max_tilt);
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const StepSurface& s : in) {
    std::ostringstream why;
    const double nn = s.normal.norm();
    if (s.polygon.size() < 3)
      why << "surface " << s.id << ": fewer than 3 boundary points";
    else if (!(nn > 0.5 && nn < 2) || !std::isfinite(nn))
      why << "surface " << s.id << ": no unit normal";
    else if (s.normal.z() / nn < cos_tilt)
      why << "surface " << s.id << ": tilted " << std::acos(std::min(1.0, s.normal.z() / nn)) << " rad (max_tilt "
          << max_tilt << ")";
    if (!why.str().empty()) {
      ignored_.push_back(why.str());
      continue;
    }
    Surface t;
    t.id = s.id;
    t.normal = s.normal / nn;
    t.d = t.normal.dot(s.centroid);
    t.x0 = t.y0 = std::numeric_limits<double>::infinity();
    t.x1 = t.y1 = -t.x0;
    t.z0 = std::numeric_limits<double>::infinity(), t.z1 = -t.z0;
    for (const Vec3& p : s.polygon) {
      t.z0 = std::min(t.z0, p.z()), t.z1 = std::max(t.z1, p.z());
      t.px.push_back(p.x());
      t.py.push_back(p.y());
      t.x0 = std::min(t.x0, p.x()), t.x1 = std::max(t.x1, p.x());
      t.y0 = std::min(t.y0, p.y()), t.y1 = std::max(t.y1, p.y());
    }
    // A convex counter-clockwise polygon (treads, stones, box tops) is tested by its edges' half
    // planes, a x + b y >= c; any other by the crossing number.
    const size_t n = t.px.size();
    t.convex = true;
    for (size_t i = 0; i < n && t.convex; ++i) {
      const size_t j = (i + 1) % n, k = (i + 2) % n;
      t.convex = (t.px[j] - t.px[i]) * (t.py[k] - t.py[j]) - (t.py[j] - t.py[i]) * (t.px[k] - t.px[j]) >= 0;
    }
    if (t.convex)
      for (size_t i = 0; i < n; ++i) {
        const size_t j = (i + 1) % n;
        const double a = t.py[i] - t.py[j], b = t.px[j] - t.px[i];
        t.edges.push_back({a, b, a * t.px[i] + b * t.py[i]});
      }
    std::vector<Eigen::Vector2d> points;
    for (size_t i = 0; i < n; ++i) points.emplace_back(t.px[i], t.py[i]);
    Eigen::Vector2d sides;
    if (min_area_rectangle(points, t.solid_centre, t.solid_axis, sides)) {
      t.solid_half = 0.5 * sides;
      const Eigen::Vector2d v(-t.solid_axis.y(), t.solid_axis.x());
      for (double a : {-1.0, 1.0})  // the bounding box covers the solid: the grid finds it
        for (double b : {-1.0, 1.0}) {
          const Eigen::Vector2d c = t.solid_centre + a * t.solid_half.x() * t.solid_axis + b * t.solid_half.y() * v;
          t.x0 = std::min(t.x0, c.x()), t.x1 = std::max(t.x1, c.x()), t.y0 = std::min(t.y0, c.y()),
          t.y1 = std::max(t.y1, c.y());
        }
    }
    x0 = std::min(x0, t.x0), x1 = std::max(x1, t.x1), y0 = std::min(y0, t.y0), y1 = std::max(y1, t.y1);
    surfaces_.push_back(std::move(t));
  }
  if (surfaces_.empty()) return;
  gx0_ = x0, gy0_ = y0;
  // Cell counts in double first: a map kilometres wide gets coarser cells, never an overflow.
  const double cx = std::max(1.0, std::ceil((x1 - x0) / cell_)), cy = std::max(1.0, std::ceil((y1 - y0) / cell_));
  if (cx * cy > 4e6) cell_ *= std::sqrt(cx * cy / 4e6);
  nx_ = static_cast<int>(std::min(4e6, std::max(1.0, std::ceil((x1 - x0) / cell_))));
  ny_ = static_cast<int>(std::min(4e6, std::max(1.0, std::ceil((y1 - y0) / cell_))));
  grid_.assign(static_cast<size_t>(nx_) * ny_, {});
  for (size_t s = 0; s < surfaces_.size(); ++s) {
    const Surface& t = surfaces_[s];
    const int i0 = std::clamp(static_cast<int>((t.x0 - gx0_) / cell_), 0, nx_ - 1);
    const int i1 = std::clamp(static_cast<int>((t.x1 - gx0_) / cell_), 0, nx_ - 1);
    const int j0 = std::clamp(static_cast<int>((t.y0 - gy0_) / cell_), 0, ny_ - 1);
    const int j1 = std::clamp(static_cast<int>((t.y1 - gy0_) / cell_), 0, ny_ - 1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) grid_[static_cast<size_t>(j) * nx_ + i].push_back(static_cast<int>(s));
  }
}

namespace {

double segment_distance(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay, l2 = dx * dx + dy * dy;
  const double t = l2 > 0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(px - ax - t * dx, py - ay - t * dy);
}

}  // namespace

std::string SupportIndex::unreachable(const Vec3& start_left, const Vec3& start_right, const Vec3& goal, double reach,
                                      double dz_min, double dz_max) const {
  const int n = static_cast<int>(surfaces_.size());
  // Horizontal distance of a point to a surface (0 inside), and between two surfaces.
  auto point_distance = [&](int s, double x, double y) {
    if (inside(s, x, y)) return 0.0;
    const Surface& t = surfaces_[s];
    double d = std::numeric_limits<double>::infinity();
    for (size_t i = 0, j = t.px.size() - 1; i < t.px.size(); j = i++)
      d = std::min(d, segment_distance(x, y, t.px[j], t.py[j], t.px[i], t.py[i]));
    return d;
  };
  auto cross = [](double ax, double ay, double bx, double by, double cx, double cy) {
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  };
  auto surface_distance = [&](int a, int b) {
    const Surface &s = surfaces_[a], &t = surfaces_[b];
    if (s.x0 > t.x1 + reach || t.x0 > s.x1 + reach || s.y0 > t.y1 + reach || t.y0 > s.y1 + reach)
      return std::numeric_limits<double>::infinity();
    // Edges that cross: the polygons overlap although no vertex lies inside the other.
    for (size_t i = 0, j = s.px.size() - 1; i < s.px.size(); j = i++)
      for (size_t k = 0, l = t.px.size() - 1; k < t.px.size(); l = k++) {
        const double d1 = cross(s.px[j], s.py[j], s.px[i], s.py[i], t.px[l], t.py[l]);
        const double d2 = cross(s.px[j], s.py[j], s.px[i], s.py[i], t.px[k], t.py[k]);
        const double d3 = cross(t.px[l], t.py[l], t.px[k], t.py[k], s.px[j], s.py[j]);
        const double d4 = cross(t.px[l], t.py[l], t.px[k], t.py[k], s.px[i], s.py[i]);
        if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0))) return 0.0;
      }
    double d = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < s.px.size(); ++i) d = std::min(d, point_distance(b, s.px[i], s.py[i]));
    for (size_t i = 0; i < t.px.size(); ++i) d = std::min(d, point_distance(a, t.px[i], t.py[i]));
    return d;
  };
  auto heights_fit = [&](int a, int b) {  // some point of b within a step's height of some point of a
    return surfaces_[b].z1 - surfaces_[a].z0 >= dz_min && surfaces_[b].z0 - surfaces_[a].z1 <= dz_max;
  };
  std::vector<char> reached(n, 0), goal_side(n, 0);
  std::vector<int> todo;
  const double goal_radius = 0.5 * reach + 0.15;
  double nearest_goal = std::numeric_limits<double>::infinity();
  // The goal's height: a stance's midpoint lies within half a step's height of its soles.
  const double goal_dz = 0.5 * std::max(std::fabs(dz_min), std::fabs(dz_max)) + 0.05;
  bool goal_height = false;
  for (int s = 0; s < n; ++s) {
    const double dg = point_distance(s, goal.x(), goal.y());
    nearest_goal = std::min(nearest_goal, dg);
    const bool level = std::fabs(height(s, goal.x(), goal.y()) - goal.z()) <= goal_dz;
    goal_side[s] = dg <= goal_radius && level;
    goal_height |= goal_side[s];
    if (point_distance(s, start_left.x(), start_left.y()) <= reach ||
        point_distance(s, start_right.x(), start_right.y()) <= reach)
      reached[s] = 1, todo.push_back(s);
  }
  char buf[200];
  if (nearest_goal > goal_radius) {
    std::snprintf(buf, sizeof buf,
                  "the goal is %.2f m from the nearest support surface (a stance's feet are within "
                  "%.2f m of its midpoint)",
                  nearest_goal, goal_radius);
    return buf;
  }
  if (!goal_height) {
    std::snprintf(buf, sizeof buf, "no support surface near the goal is within %.2f m of its height %.2f m", goal_dz,
                  goal.z());
    return buf;
  }
  if (todo.empty()) return "no support surface within a step of the start soles";
  while (!todo.empty()) {
    const int a = todo.back();
    todo.pop_back();
    if (goal_side[a]) return "";
    for (int b = 0; b < n; ++b)
      if (!reached[b] && heights_fit(a, b) && surface_distance(a, b) <= reach) reached[b] = 1, todo.push_back(b);
  }
  int count = 0;
  for (char r : reached) count += r;
  std::snprintf(buf, sizeof buf,
                "no chain of support surfaces within a step (%.2f m, heights %.2f to %.2f m) leads "
                "from the start to the goal: %d of %d surfaces reachable",
                reach, dz_min, dz_max, count, n);
  return buf;
}

double SupportIndex::height(int s, double x, double y) const {
  const Surface& t = surfaces_[s];
  return (t.d - t.normal.x() * x - t.normal.y() * y) / t.normal.z();
}

bool SupportIndex::inside(int s, double x, double y) const {
  const Surface& t = surfaces_[s];
  if (x < t.x0 || x > t.x1 || y < t.y0 || y > t.y1) return false;
  if (t.convex) {
    for (const Surface::Edge& e : t.edges)
      if (e.a * x + e.b * y < e.c) return false;
    return true;
  }
  bool in = false;  // crossing number
  const size_t n = t.px.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const double yi = t.py[i], yj = t.py[j];
    if ((yi > y) != (yj > y) && x < (t.px[j] - t.px[i]) * (y - yi) / (yj - yi) + t.px[i]) in = !in;
  }
  return in;
}

// Separating axes of two convex quadrilaterals: the solid's two axes and the sole's edge normals.
bool SupportIndex::overlaps_solid(const Surface& t, const std::array<Eigen::Vector2d, 4>& sole) const {
  if (!(t.solid_half.minCoeff() > 0)) return false;
  const Eigen::Vector2d v(-t.solid_axis.y(), t.solid_axis.x());
  const std::array<Eigen::Vector2d, 4> solid = {
      t.solid_centre - t.solid_half.x() * t.solid_axis - t.solid_half.y() * v,
      t.solid_centre + t.solid_half.x() * t.solid_axis - t.solid_half.y() * v,
      t.solid_centre + t.solid_half.x() * t.solid_axis + t.solid_half.y() * v,
      t.solid_centre - t.solid_half.x() * t.solid_axis + t.solid_half.y() * v};
  auto separated = [](const std::array<Eigen::Vector2d, 4>& p, const std::array<Eigen::Vector2d, 4>& q,
                      const Eigen::Vector2d& n) {
    double p0 = 1e300, p1 = -1e300, q0 = 1e300, q1 = -1e300;
    for (const auto& x : p) p0 = std::min(p0, n.dot(x)), p1 = std::max(p1, n.dot(x));
    for (const auto& x : q) q0 = std::min(q0, n.dot(x)), q1 = std::max(q1, n.dot(x));
    return p1 < q0 || q1 < p0;
  };
  for (const auto* poly : {&solid, &sole})
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d e = (*poly)[(i + 1) % 4] - (*poly)[i];
      if (separated(solid, sole, Eigen::Vector2d(-e.y(), e.x()))) return false;
    }
  return true;
}

bool SupportIndex::in_solid(const Surface& t, double x, double y) const {
  const Eigen::Vector2d d = Eigen::Vector2d(x, y) - t.solid_centre;
  return std::fabs(d.dot(t.solid_axis)) <= t.solid_half.x() &&
         std::fabs(d.x() * -t.solid_axis.y() + d.y() * t.solid_axis.x()) <= t.solid_half.y();
}

bool SupportIndex::has_support(double x, double y, double yaw, double z_min, double z_max, const Footprint& foot,
                               Placement& out) const {
  return has_support(x, y, std::cos(yaw), std::sin(yaw), z_min, z_max, foot, out);
}

bool SupportIndex::has_support(double x, double y, double cos_yaw, double sin_yaw, double z_min, double z_max,
                               const Footprint& foot, Placement& out) const {
  if (surfaces_.empty()) return false;
  const int i = static_cast<int>(std::floor((x - gx0_) / cell_)), j = static_cast<int>(std::floor((y - gy0_) / cell_));
  if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return false;
  const double a = 0.5 * foot.length + foot.margin, b = 0.5 * foot.width + foot.margin;
  const Vec3 heading(cos_yaw, sin_yaw, 0);
  int best = -1;
  double best_z = -std::numeric_limits<double>::infinity();
  Mat3 best_R;
  for (int s : grid_[static_cast<size_t>(j) * nx_ + i]) {
    const double z = height(s, x, y);
    if (z < z_min || z > z_max || z <= best_z || !inside(s, x, y)) continue;
    // The sole frame on the plane: z = n, x = the heading projected onto the plane.
    const Vec3& n = surfaces_[s].normal;
    const Vec3 ex = (heading - heading.dot(n) * n).normalized(), ey = n.cross(ex);
    bool all = true;
    for (int c = 0; c < 4 && all; ++c) {
      const Vec3 corner = ((c & 1) ? a : -a) * ex + ((c & 2) ? b : -b) * ey;
      all = inside(s, x + corner.x(), y + corner.y());
    }
    if (!all) continue;
    best = s, best_z = z;
    best_R.col(0) = ex, best_R.col(1) = ey, best_R.col(2) = n;
  }
  if (best < 0) return false;
  // Not under another surface: a solid's top within `headroom` above the sole's centre or any
  // corner of its footprint grown by the clearance (the ground under a step of the scene, which
  // perception never sees; a toe under a tread's nose or against its riser).
  auto under_another = [&](double px, double py, double above = 1e-3) {
    const int ci = static_cast<int>(std::floor((px - gx0_) / cell_)),
              cj = static_cast<int>(std::floor((py - gy0_) / cell_));
    if (ci < 0 || cj < 0 || ci >= nx_ || cj >= ny_) return false;
    for (int s : grid_[static_cast<size_t>(cj) * nx_ + ci]) {
      if (s == best) continue;
      const double z = height(s, px, py);
      if (z > best_z + above && z <= best_z + headroom_ && (inside(s, px, py) || in_solid(surfaces_[s], px, py)))
        return true;
    }
    return false;
  };
  if (under_another(x, y)) return false;
  for (int c = 0; c < 4; ++c) {
    const double ca = a + clearance_, cb = b + clearance_;
    const Vec3 corner = ((c & 1) ? ca : -ca) * best_R.col(0) + ((c & 2) ? cb : -cb) * best_R.col(1);
    if (under_another(x + corner.x(), y + corner.y())) return false;
  }
  // ... nor overlapping a higher solid between its corners: a block turned against the sole pokes
  // a corner into its side while every corner of the footprint is clear (the contact planner's
  // stances then found the foot 5-40 mm inside the block).
  {
    const double ca = a + clearance_, cb = b + clearance_;
    const Eigen::Vector2d c(x, y), u = ca * best_R.col(0).head<2>(), v = cb * best_R.col(1).head<2>();
    const std::array<Eigen::Vector2d, 4> sole = {c - u - v, c + u - v, c + u + v, c - u + v};
    double bx0 = 1e300, bx1 = -1e300, by0 = 1e300, by1 = -1e300;
    for (const auto& p : sole)
      bx0 = std::min(bx0, p.x()), bx1 = std::max(bx1, p.x()), by0 = std::min(by0, p.y()), by1 = std::max(by1, p.y());
    const int i0 = std::clamp(static_cast<int>(std::floor((bx0 - gx0_) / cell_)), 0, nx_ - 1),
              i1 = std::clamp(static_cast<int>(std::floor((bx1 - gx0_) / cell_)), 0, nx_ - 1),
              j0 = std::clamp(static_cast<int>(std::floor((by0 - gy0_) / cell_)), 0, ny_ - 1),
              j1 = std::clamp(static_cast<int>(std::floor((by1 - gy0_) / cell_)), 0, ny_ - 1);
    for (int cj = j0; cj <= j1; ++cj)
      for (int ci = i0; ci <= i1; ++ci)
        for (int s : grid_[static_cast<size_t>(cj) * nx_ + ci]) {
          if (s == best) continue;
          const double z = height(s, x, y);
          if (z > best_z + 1e-3 && z <= best_z + headroom_ && overlaps_solid(surfaces_[s], sole)) return false;
        }
  }
  if (shin_clearance_ > 0)  // the front edge's corners and middle, shin_clearance beyond the toe
    for (const double side : {-b, 0.0, b}) {
      const Vec3 p = (a + clearance_ + shin_clearance_) * best_R.col(0) + side * best_R.col(1);
      if (under_another(x + p.x(), y + p.y(), shin_above_)) return false;
    }
  out.sole.R = best_R;
  out.sole.p = Vec3(x, y, best_z);
  out.surface = best;
  out.surface_id = surfaces_[best].id;
  return true;
}

}  // namespace mc
