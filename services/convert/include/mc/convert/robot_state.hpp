// robot_state_t -> libmc configuration and velocities, by joint name.
#pragma once

#include <string>

#include "mc/joint_command_t.hpp"
#include "mc/model/data.hpp"
#include "mc/robot_state_t.hpp"

namespace mc::convert {

struct RobotState {
  double time = 0;  // [s] utime / 1e6
  Configuration config;
  Eigen::VectorXd nu;               // (v_b, w_b, qdot), world axes, nv
  Eigen::VectorXd tau;              // measured joint torques, nq
  std::vector<Eigen::VectorXd> ft;  // per sensor, frame given by ft_frame
  std::vector<int> ft_frame;        // model frame of each sensor (-1: unknown)
};

// "" when every joint of the model is in the message once and no name is unknown; else the
// first problem.
std::string check_joints(const Model& model, const robot_state_t& m);
// Converts after check_joints() passed (throws std::invalid_argument otherwise).
RobotState to_state(const Model& model, const robot_state_t& m);

// A command that holds the joints of `state` at `positions` (in its joint order) by the
// simulator's joint PD, no feed-forward torque: for tools and tests that pose the robot.
joint_command_t pd_hold_command(const robot_state_t& state, const std::vector<double>& positions, double kp, double kd);

}  // namespace mc::convert
