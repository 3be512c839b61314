#include "mc/convert/robot_state.hpp"

#include <Eigen/Geometry>
#include <stdexcept>

#include "mc/convert/geometry.hpp"

namespace mc::convert {

std::string check_joints(const Model& model, const robot_state_t& m) {
  std::vector<int> seen(static_cast<size_t>(model.nq()), 0);
  for (int i = 0; i < m.num_joints; ++i) {
    const int j = model.joint_index(m.joint_name[i]);
    if (j < 0) return "unknown joint name '" + m.joint_name[i] + "' (not in " + model.name + ")";
    if (seen[static_cast<size_t>(j)]++) return "joint '" + m.joint_name[i] + "' appears twice";
  }
  for (int j = 0; j < model.nq(); ++j)
    if (!seen[static_cast<size_t>(j)]) return "joint '" + model.joints[j].name + "' is missing";
  return "";
}

RobotState to_state(const Model& model, const robot_state_t& m) {
  if (const std::string err = check_joints(model, m); !err.empty()) throw std::invalid_argument(err);
  RobotState s;
  s.time = static_cast<double>(m.utime) * 1e-6;
  s.config = Configuration::neutral(model);
  const Pose base = to_pose(m.base_pose);
  s.config.base_position = base.p;
  s.config.base_orientation = Eigen::Quaterniond(base.R);
  s.nu = Eigen::VectorXd::Zero(model.nv());
  s.tau = Eigen::VectorXd::Zero(model.nq());
  for (int k = 0; k < 3; ++k) s.nu[k] = m.base_twist.linear[k], s.nu[3 + k] = m.base_twist.angular[k];
  for (int i = 0; i < m.num_joints; ++i) {
    const int j = model.joint_index(m.joint_name[i]);
    s.config.q[j] = m.joint_position[i];
    s.nu[6 + j] = m.joint_velocity[i];
    s.tau[j] = m.joint_effort[i];
  }
  for (int i = 0; i < m.num_ft_sensors; ++i) {
    s.ft.push_back(to_vector(m.ft_wrench[i]));
    s.ft_frame.push_back(model.frame_index(m.ft_sensor_name[i]));
  }
  return s;
}

joint_command_t pd_hold_command(const robot_state_t& state, const std::vector<double>& positions, double kp,
                                double kd) {
  joint_command_t c{};
  c.utime = state.utime;
  c.robot_name = state.robot_name;
  c.num_joints = state.num_joints;
  c.joint_name = state.joint_name;
  c.position = positions;
  c.velocity = c.torque = std::vector<double>(positions.size(), 0.0);
  c.kp = std::vector<double>(positions.size(), kp);
  c.kd = std::vector<double>(positions.size(), kd);
  return c;
}

}  // namespace mc::convert
