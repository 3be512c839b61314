// Planning tasks for a scene, read from config/tasks/SCENE.yaml: the footsteps to take (FROM_SCENE
// requests), the hand-contact candidates (also for FROM_FOOTSTEPS requests without their own) and
// the goal stance the mission walks to when the step planner finds the footsteps (Sec. III).
//
//   scene: stairs_paper
//   footsteps:                                   # optional: sole frames to reach, in order
//     - {foot: left, position: [0.36, 0.095, 0.05], yaw: 0}
//     - {foot: right, position: [1.2, -0.1, 0.1], orientation: [0.996, 0, -0.087, 0]}  # a tilted sole
//   hands:                                       # grasp candidates along a scene shape's axis
//     - {end_effector: l_grasp, along: handrail, x: [0.20, 0.64, 1.08]}   # where it crosses world x
//     - {end_effector: r_grasp, along: rail_2, s: [-0.4, 0, 0.4]}         # from its centre along its axis
//     - {end_effector: r_grasp, along: rail_3, spacing: 0.2}              # every 0.2 m of its length
// A footstep's orientation is the sole frame's (w, x, y, z; z along the surface's normal), or its
// yaw about the world's z. A rail may run in any direction (x: any not perpendicular to world x).
//   goal: {position: [1.3, 0, 0.6], yaw: 0}      # optional: the stance's midpoint between the soles
//
// Errors name the file and the entry.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "mc/model/spatial.hpp"

namespace mc {

class TaskError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TaskFootstep {
  bool left = true;
  Vec3 position = Vec3::Zero();  // of the sole frame, world [m]
  double yaw = 0;                // [rad]
  bool has_orientation = false;  // then `orientation` is the sole frame's and yaw is unused
  Mat3 orientation = Mat3::Identity();
};

struct TaskHands {
  std::string end_effector;  // grasp frame of the hand
  std::string along;         // scene shape whose axis holds the candidates (a handrail)
  std::vector<double> x;     // world x where each candidate's point of the axis lies [m], or
  std::vector<double> s;     // its distance from the shape's centre along the axis [m], or
  double spacing = 0;        // candidates this far apart over the axis' length [m]
};

struct Task {
  std::string scene;
  std::vector<TaskFootstep> footsteps;
  std::vector<TaskHands> hands;
  bool has_goal = false;
  Vec3 goal_position = Vec3::Zero();  // [m] midpoint of the soles
  double goal_yaw = 0;                // [rad]
};

Task load_task(const std::string& path);
Task parse_task(const std::string& yaml, const std::string& origin);

}  // namespace mc
