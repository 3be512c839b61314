#include "mc/steps/subgoal.hpp"

#include <algorithm>
#include <cmath>

namespace mc {

std::vector<Subgoal> subgoals_toward(const std::vector<SurfaceSummary>& surfaces, const Vec3& stance, const Pose& goal,
                                     const SubgoalOptions& o) {
  auto horizontal = [](const Vec3& a, const Vec3& b) { return (a - b).head<2>().norm(); };
  const double from_here = horizontal(stance, goal.p);
  std::vector<std::pair<double, Subgoal>> found;  // (area, candidate)
  for (const SurfaceSummary& s : surfaces) {
    if (!(s.area >= o.min_area) || !(std::acos(std::clamp(s.normal.z(), -1.0, 1.0)) <= o.max_tilt)) continue;
    const double d = horizontal(s.centroid, goal.p);
    if (!(d <= from_here - o.min_progress)) continue;
    Subgoal g;
    g.surface_id = s.id;
    g.stance.R = goal.R;
    g.stance.p = s.centroid;
    g.distance_to_goal = d;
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
