#include "mc/steps/subgoal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mc {
namespace {

using Vec2 = Eigen::Vector2d;

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

bool inside(const std::vector<Vec2>& poly, const Vec2& p) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 &a = poly[i], &b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      in = !in;
  }
  return in;
}

double clearance(const std::vector<Vec2>& poly, const Vec2& p) {
  double c = std::numeric_limits<double>::infinity();
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++)
    c = std::min(c, distance_to_segment(p, poly[j], poly[i]));
  return c;
}

}  // namespace

bool goal_on_map(const std::vector<SurfaceSummary>& surfaces, const Vec3& goal, double tolerance) {
  const Vec2 g = goal.head<2>();
  for (const SurfaceSummary& s : surfaces) {
    if (s.boundary.size() < 3 || !(s.normal.z() > 1e-3)) continue;
    std::vector<Vec2> poly;
    for (const Vec3& b : s.boundary) poly.push_back(b.head<2>());
    if (!inside(poly, g) && clearance(poly, g) > tolerance) continue;
    // the surface's plane under the goal
    const double z = s.centroid.z() - s.normal.head<2>().dot(g - s.centroid.head<2>()) / s.normal.z();
    if (std::fabs(z - goal.z()) <= tolerance) return true;
  }
  return false;
}

Vec3 stance_point_on(const SurfaceSummary& s, const Vec3& from, const Vec3& to, double margin) {
  if (s.boundary.size() < 3 || !(std::fabs(s.normal.z()) > 1e-3)) return s.centroid;
  std::vector<Vec2> poly;
  Vec2 lo = Vec2::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const Vec3& b : s.boundary) {
    poly.push_back(b.head<2>());
    lo = lo.cwiseMin(poly.back()), hi = hi.cwiseMax(poly.back());
  }
  // candidates on a grid of about 4000 cells over the bounding box, 1 cm at the finest
  const Vec2 extent = hi - lo;
  const double cell = std::max(0.01, std::sqrt(extent.x() * extent.y() / 4000.0));
  struct Candidate {
    Vec2 p;
    double clearance, off_way, to_goal;
  };
  std::vector<Candidate> found;
  double best_clearance = 0;
  const Vec2 a = from.head<2>(), b = to.head<2>();
  for (double x = lo.x() + 0.5 * cell; x < hi.x(); x += cell)
    for (double y = lo.y() + 0.5 * cell; y < hi.y(); y += cell) {
      const Vec2 p(x, y);
      if (!inside(poly, p)) continue;
      found.push_back({p, clearance(poly, p), distance_to_segment(p, a, b), (p - b).norm()});
      best_clearance = std::max(best_clearance, found.back().clearance);
    }
  if (found.empty()) return s.centroid;
  // the margin, or the most central points (within a cell) of a surface too narrow for it
  const double need = std::min(margin, best_clearance - cell);
  double nearest_way = std::numeric_limits<double>::infinity();
  for (const Candidate& c : found)
    if (c.clearance >= need) nearest_way = std::min(nearest_way, c.off_way);
  const Candidate* pick = nullptr;
  for (const Candidate& c : found)
    if (c.clearance >= need && c.off_way <= nearest_way + cell && (!pick || c.to_goal < pick->to_goal)) pick = &c;
  // on the surface's plane through its centroid
  const Vec2 d = pick->p - s.centroid.head<2>();
  const double z = s.centroid.z() - (s.normal.x() * d.x() + s.normal.y() * d.y()) / s.normal.z();
  return Vec3(pick->p.x(), pick->p.y(), z);
}

std::vector<Subgoal> subgoals_toward(const std::vector<SurfaceSummary>& surfaces, const Vec3& stance, const Pose& goal,
                                     const SubgoalOptions& o) {
  auto horizontal = [](const Vec3& a, const Vec3& b) { return (a - b).head<2>().norm(); };
  const double from_here = horizontal(stance, goal.p);
  std::vector<std::pair<double, Subgoal>> found;  // (area, candidate)
  for (const SurfaceSummary& s : surfaces) {
    if (!(s.area >= o.min_area) || !(std::acos(std::clamp(s.normal.z(), -1.0, 1.0)) <= o.max_tilt)) continue;
    Subgoal g;
    g.surface_id = s.id;
    g.stance.R = goal.R;
    g.stance.p = stance_point_on(s, stance, goal.p, o.stance_margin);
    g.distance_to_goal = horizontal(g.stance.p, goal.p);
    if (!(g.distance_to_goal <= from_here - o.min_progress)) continue;
    found.emplace_back(s.area, g);
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
    if (a.second.distance_to_goal != b.second.distance_to_goal)
      return a.second.distance_to_goal < b.second.distance_to_goal;
    if (a.first != b.first) return a.first > b.first;
    return a.second.surface_id < b.second.surface_id;
  });
  std::vector<Subgoal> out;
  for (auto& f : found) out.push_back(f.second);
  return out;
}

}  // namespace mc
