#include "mc/convert/plan.hpp"

#include <Eigen/Geometry>
#include <set>

#include "mc/convert/contacts.hpp"
#include "mc/convert/geometry.hpp"
#include "mc/model/kinematics.hpp"

namespace mc::convert {

whole_body_plan_t to_msg(const Model& model, const SequencePlan& plan) {
  whole_body_plan_t m{};
  m.robot_name = model.name;
  m.status = plan.ok ? whole_body_plan_t::OK : whole_body_plan_t::FAILED;
  m.message = plan.message;
  m.num_joints = model.nq();
  for (const auto& j : model.joints) m.joint_name.push_back(j.name);
  m.sequence = to_msg(plan.sequence);
  m.planning_time = plan.planning_time;
  std::set<std::string> end_effectors;
  for (const auto& s : plan.sequence)
    for (const auto& c : s) end_effectors.insert(c.end_effector);
  Data data(model);
  for (const auto& w : plan.waypoints) {
    const ContactSet& set = plan.sequence[static_cast<size_t>(w.contact_set)];
    whole_body_waypoint_t o{};
    o.time = w.time;
    o.contact_set = w.contact_set;
    o.phase = w.phase;
    const Eigen::Quaterniond q(w.y.base_rotation);
    for (int k = 0; k < 3; ++k) o.com_position[k] = w.y.com[k];
    o.hip_orientation[0] = q.w(), o.hip_orientation[1] = q.x(), o.hip_orientation[2] = q.y();
    o.hip_orientation[3] = q.z();
    o.num_joints = model.nq();
    o.joint_position.assign(w.y.q.data(), w.y.q.data() + w.y.q.size());
    o.joint_velocity.assign(static_cast<size_t>(model.nq()), 0.0);
    for (int k = 0; k < 3; ++k)
      o.com_velocity[k] = w.com_velocity[k], o.hip_angular_velocity[k] = w.hip_angular_velocity[k];
    if (w.joint_velocity.size() == model.nq())
      o.joint_velocity.assign(w.joint_velocity.data(), w.joint_velocity.data() + w.joint_velocity.size());
    for (const auto& F : w.wrenches) o.wrenches.push_back(to_wrench(F));
    o.num_wrenches = static_cast<int32_t>(o.wrenches.size());
    forward_kinematics(model, data, w.config);
    for (const auto& ee : end_effectors) {
      bool in_contact = false;
      for (const auto& c : set) in_contact |= c.end_effector == ee;
      if (in_contact) continue;
      o.end_effector.push_back(ee);
      o.end_effector_pose.push_back(to_msg(frame_pose(model, data, model.frame(ee))));
    }
    o.num_end_effectors = static_cast<int32_t>(o.end_effector.size());
    m.waypoints.push_back(std::move(o));
  }
  m.num_waypoints = static_cast<int32_t>(m.waypoints.size());
  return m;
}

DecodedPlan to_plan(const Model& model, const whole_body_plan_t& m) {
  DecodedPlan out;
  SequencePlan& p = out.plan;
  p.ok = m.status == whole_body_plan_t::OK;
  p.message = m.message;
  p.planning_time = m.planning_time;
  p.sequence = to_sequence(m.sequence);
  if (!m.robot_name.empty() && m.robot_name != model.name)
    return out.error = "plan for robot '" + m.robot_name + "', the model is '" + model.name + "'", out;
  if (m.num_joints != model.nq())
    return out.error = "plan has " + std::to_string(m.num_joints) + " joints, the model " + std::to_string(model.nq()),
           out;
  std::vector<int> index(static_cast<size_t>(m.num_joints));
  for (int i = 0; i < m.num_joints; ++i) {
    index[static_cast<size_t>(i)] = model.joint_index(m.joint_name[i]);
    if (index[static_cast<size_t>(i)] < 0) return out.error = "plan names unknown joint '" + m.joint_name[i] + "'", out;
  }
  if (const std::string err = check_contacts(model, p.sequence); !err.empty()) return out.error = err, out;
  Data data(model);
  for (int i = 0; i < m.num_waypoints; ++i) {
    const whole_body_waypoint_t& w = m.waypoints[i];
    const std::string where = "waypoint " + std::to_string(i);
    if (w.contact_set >= m.sequence.num_sets) return out.error = where + ": contact set out of range", out;
    if (w.num_joints != m.num_joints) return out.error = where + ": joint count differs from the plan's", out;
    const ContactSet& set = p.sequence[static_cast<size_t>(w.contact_set)];
    if (w.num_wrenches != static_cast<int>(set.size()))
      return out.error = where + ": " + std::to_string(w.num_wrenches) + " wrenches for " + std::to_string(set.size()) +
                         " contacts",
             out;
    if (i > 0 && w.time < m.waypoints[i - 1].time) return out.error = where + ": time goes backwards", out;
    PlanWaypoint o;
    o.time = w.time;
    o.contact_set = w.contact_set;
    o.phase = w.phase;
    o.y.com = Vec3(w.com_position[0], w.com_position[1], w.com_position[2]);
    o.y.base_rotation =
        Eigen::Quaterniond(w.hip_orientation[0], w.hip_orientation[1], w.hip_orientation[2], w.hip_orientation[3])
            .normalized()
            .toRotationMatrix();
    o.y.q = Eigen::VectorXd::Zero(model.nq());
    o.joint_velocity = Eigen::VectorXd::Zero(model.nq());
    for (int j = 0; j < w.num_joints; ++j) {
      o.y.q[index[static_cast<size_t>(j)]] = w.joint_position[j];
      o.joint_velocity[index[static_cast<size_t>(j)]] = w.joint_velocity[j];
    }
    o.com_velocity = Vec3(w.com_velocity[0], w.com_velocity[1], w.com_velocity[2]);
    o.hip_angular_velocity = Vec3(w.hip_angular_velocity[0], w.hip_angular_velocity[1], w.hip_angular_velocity[2]);
    o.config = from_com_configuration(model, data, o.y);
    for (size_t c = 0; c < set.size(); ++c) {
      const Eigen::Matrix<double, 6, 1> F = to_vector(w.wrenches[c]);
      o.wrenches.push_back(set[c].dim() == 6 ? Eigen::VectorXd(F) : Eigen::VectorXd(F.head<3>()));
    }
    p.waypoints.push_back(std::move(o));
  }
  if (!p.waypoints.empty()) p.duration = p.waypoints.back().time;
  return out;
}

}  // namespace mc::convert
