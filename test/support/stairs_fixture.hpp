// The paper's stairs for tests and benchmarks: obstacles from config/scenes/stairs_paper.yaml,
// TORO's crouched start, and the CoM shift over the right foot with the hand on the rail
// ([L1, R1, H1] towards [R1, H1]) used to reproduce Fig. 5.
#pragma once

#include <stdexcept>

#include "mc/collision/collision_checker.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/stance/hierarchical_ik.hpp"
#include "scene.hpp"
#include "scene_obstacles.hpp"

namespace mc::testing {

inline std::vector<Obstacle> stairs_obstacles() {
  return scene_obstacles(load_scene(std::string(MC_CONFIG_DIR) + "/scenes/stairs_paper.yaml"));
}

inline Contact foot_contact(const std::string& ee, const std::string& label, const Vec3& p, double yaw = 0) {
  Contact c;
  c.end_effector = ee, c.label = label, c.pose.p = p;
  c.pose.R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  c.friction = 0.7, c.torsional_friction = 0.02, c.min_normal_force = 10;
  return c;
}

inline Contact rail_contact(const std::string& label, double x) {
  Contact c;
  c.end_effector = "l_grasp", c.label = label, c.type = Contact::Type::kBilateral;
  c.pose.p = Vec3(x, 0.75, 1.2);  // the rail: 0.75 m to the left, 1.2 m high
  return c;
}

// Knees bent a little, soles on z = 0.
inline ComConfiguration crouched_start(const Model& m) {
  Data d(m);
  Configuration c = Configuration::neutral(m);
  for (const char* side : {"l_", "r_"}) {
    c.q[m.joint(std::string(side) + "hip_pitch")] = -0.15;
    c.q[m.joint(std::string(side) + "knee")] = 0.3;
    c.q[m.joint(std::string(side) + "ankle_pitch")] = -0.15;
  }
  forward_kinematics(m, d, c);
  c.base_position.z() = -frame_pose(m, d, m.frame("l_sole")).p.z();
  return to_com_configuration(m, d, c);
}

inline StanceOptions toro_stance_options() {
  StanceOptions o;
  o.singular_joints = {"l_knee", "r_knee"};
  return o;
}

struct ComShiftTransition {
  std::vector<Contact> contacts;  // [R1 (anchor), L1, H1]
  Eigen::VectorXd q_start, q_goal;
};

inline ComShiftTransition com_shift_transition(const Model& m, CollisionChecker& checker) {
  ComShiftTransition t;
  const Contact r1 = foot_contact("r_sole", "R1", Vec3(0.03, -0.095, 0));
  const Contact l1 = foot_contact("l_sole", "L1", Vec3(0.03, 0.095, 0));
  const Contact h1 = rail_contact("H1", 0.2);
  t.contacts = {r1, l1, h1};
  StanceSolver solver(m, toro_stance_options());
  solver.set_collision_checker(&checker);
  const StanceResult a = solver.solve(t.contacts, crouched_start(m));
  const std::vector<Contact> support = {r1, h1};  // the next set must hold it
  const StanceResult b = solver.solve(t.contacts, a.y, &a.y, &support);
  if (!a.ok() || !b.ok()) throw std::runtime_error("transition stances: " + a.message + " " + b.message);
  t.q_start = a.y.q, t.q_goal = b.y.q;
  return t;
}

}  // namespace mc::testing
