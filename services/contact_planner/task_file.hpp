// Planning tasks for a scene, read from config/tasks/SCENE.yaml: the footsteps to take (FROM_SCENE
// requests), the hand-contact candidates (also for FROM_FOOTSTEPS requests without their own) and
// the goal stance the mission walks to when the step planner finds the footsteps (Sec. III).
//
//   scene: stairs_paper
//   footsteps:                                   # optional: sole frames to reach, in order
//     - {foot: left, position: [0.36, 0.095, 0.05], yaw: 0}
//   hands:                                       # grasp candidates along a scene shape's axis
//     - {end_effector: l_grasp, along: handrail, x: [0.20, 0.64, 1.08]}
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
};

struct TaskHands {
  std::string end_effector;  // grasp frame of the hand
  std::string along;         // scene shape whose axis holds the candidates (a handrail)
  std::vector<double> x;     // world x of each candidate on that axis [m]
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
