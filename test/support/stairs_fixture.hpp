// The paper's stairs for tests and benchmarks: obstacles from config/scenes/stairs_paper.yaml,
// TORO's crouched start and stance options, and the Fig. 8 contact sequence of a staircase.
#pragma once

#include <stdexcept>

#include "crouched_start.hpp"
#include "mc/collision/collision_checker.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/plan/contact_sequence.hpp"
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
  c.target = "handrail";          // the scenes' graspable rail, which the gripper closes on
  c.pose.p = Vec3(x, 0.75, 1.2);  // the rail: 0.75 m to the left, 1.2 m high
  return c;
}

inline StanceOptions toro_stance_options() {
  StanceOptions o;
  o.singular_joints = {"l_knee", "r_knee"};
  return o;
}

// Feet side by side on each tread (the first placements at x = 0.03, y = +-0.095), hand holds at
// grasp_x along a rail at (rail_y, rail_z0 + rail_slope x): the sequence of Fig. 8.
inline ContactSequence stairs_sequence(double first_x, double depth, double riser, int steps, double rail_y,
                                       double rail_z0, double rail_slope, const std::vector<double>& grasp_x) {
  const ContactSet initial = {foot_contact("l_sole", "L1", Vec3(0.03, 0.095, 0)),
                              foot_contact("r_sole", "R1", Vec3(0.03, -0.095, 0))};
  std::vector<Contact> footsteps;
  for (int i = 1; i <= steps; ++i) {
    const double x = first_x + depth * (i - 1), z = riser * i;
    footsteps.push_back(foot_contact("l_sole", "L" + std::to_string(i + 1), Vec3(x, 0.095, z)));
    footsteps.push_back(foot_contact("r_sole", "R" + std::to_string(i + 1), Vec3(x, -0.095, z)));
  }
  std::vector<Contact> hands;
  for (size_t k = 0; k < grasp_x.size(); ++k) {
    Contact h = rail_contact("H" + std::to_string(k + 1), grasp_x[k]);
    h.pose.p = Vec3(grasp_x[k], rail_y, rail_z0 + rail_slope * grasp_x[k]);
    hands.push_back(h);
  }
  return build_contact_sequence(initial, footsteps, hands);
}

// config/scenes/stairs_paper.yaml: 0.22 m treads from x = 0.25, 0.05 m risers, rail at y 0.75, z 1.2
inline ContactSequence paper_stairs_sequence() {
  return stairs_sequence(0.36, 0.22, 0.05, 3, 0.75, 1.2, 0.0, {0.20, 0.64, 1.08});
}

}  // namespace mc::testing
