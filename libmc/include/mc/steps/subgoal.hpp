// Walking towards a goal the map does not show yet (Sec. III over a growing map, Sec. II-B): the
// first view of a staircase shows its lower steps only, so the footstep search to a goal on the
// top finds no surface there. The stances on the way to try instead: one on each perceived
// surface that brings the robot nearer the goal, nearest to the goal first. After walking to
// one, the robot sees more and plans again.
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
};

struct SubgoalOptions {
  double min_progress = 0.1;  // [m] nearer the goal (horizontally) than the current stance by this
  double max_tilt = 0.3;      // [rad] steeper surfaces are not stood on
  double min_area = 0.04;     // [m^2] smaller ones cannot hold a stance
};

struct Subgoal {
  int64_t surface_id = 0;
  Pose stance;                  // at the surface's centroid, the goal's heading
  double distance_to_goal = 0;  // [m] horizontal
};

// Nearest to the goal first (ties: the larger surface first), so deterministic for one map.
std::vector<Subgoal> subgoals_toward(const std::vector<SurfaceSummary>& surfaces, const Vec3& stance, const Pose& goal,
                                     const SubgoalOptions& options = {});

}  // namespace mc
