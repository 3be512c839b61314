// Walking towards a goal the map does not show yet (Sec. III over a growing map, Sec. II-B): the
// first view of a staircase shows its lower steps only, so the footstep search to a goal on the
// top finds no surface there. The stances on the way to try instead: one on each perceived
// surface that brings the robot nearer the goal, nearest to the goal first. After walking to
// one, the robot sees more and plans again.
//
// Where on a surface: a surface seen in part (a tread cut by the image border) has its centroid
// far to one side of the way, so the stance is not the centroid. It is the point of the surface
// that keeps a stance's margin from its edges (or, on a surface too narrow for the margin, the
// most central points), nearest to the straight way from the robot to the goal, and of those the
// one nearest the goal: on a tread, its middle line where the way crosses it; on the ground
// before a staircase, a margin before the first riser.
#pragma once

#include <cstdint>
#include <vector>

#include "mc/model/spatial.hpp"

namespace mc {

struct SurfaceSummary {
  int64_t id = 0;
  Vec3 centroid = Vec3::Zero();  // world frame
  Vec3 normal = Vec3::UnitZ();   // unit, up
  double area = 0;               // [m^2]
  std::vector<Vec3> boundary;    // world frame, a closed polygon seen from above; empty: the centroid is the stance
};

struct SubgoalOptions {
  double min_progress = 0.1;    // [m] nearer the goal (horizontally) than the current stance by this
  double max_tilt = 0.3;        // [rad] steeper surfaces are not stood on
  double min_area = 0.04;       // [m^2] smaller ones cannot hold a stance
  double stance_margin = 0.15;  // [m] from the stance's centre to the surface's edges (half a sole's length and some)
};

struct Subgoal {
  int64_t surface_id = 0;
  Pose stance;                  // on the surface (see above), the goal's heading
  double distance_to_goal = 0;  // [m] horizontal, from the stance
};

// Nearest to the goal first (ties: the larger surface first), so deterministic for one map.
std::vector<Subgoal> subgoals_toward(const std::vector<SurfaceSummary>& surfaces, const Vec3& stance, const Pose& goal,
                                     const SubgoalOptions& options = {});

// Does a perceived surface hold the goal: its plane within `tolerance` of the goal's height, the
// goal's position inside its boundary or within `tolerance` of it? A footstep search to a goal no
// surface holds searches every stance the map allows before it says no (minutes on a large floor).
bool goal_on_map(const std::vector<SurfaceSummary>& surfaces, const Vec3& goal, double tolerance);

// The point of one surface a stance on the way from `from` to `to` is placed at (see above),
// on the surface's plane; the centroid when the boundary is not a polygon.
Vec3 stance_point_on(const SurfaceSummary& surface, const Vec3& from, const Vec3& to, double stance_margin);

}  // namespace mc
