// A world for the viewer's tests and benchmark: a scene of config/scenes as SCENE, the tops of its
// boxes as SURFACE_MAP (ids from 100), footsteps on them, a whole-body plan over them, robot
// states walking along x, and the statuses: everything the page draws, with known counts.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "mc/controller_status_t.hpp"
#include "mc/depth_image_t.hpp"
#include "mc/footstep_plan_t.hpp"
#include "mc/model/model.hpp"
#include "mc/robot_model_t.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/scene_t.hpp"
#include "mc/surface_map_t.hpp"
#include "mc/whole_body_plan_t.hpp"
#include "scene.hpp"

namespace mc::testing {

inline pose_t to_pose(const Vec3& p, const Eigen::Quaterniond& q) {
  pose_t out{};
  for (int k = 0; k < 3; ++k) out.position[k] = p[k];
  out.orientation[0] = q.w(), out.orientation[1] = q.x(), out.orientation[2] = q.y(), out.orientation[3] = q.z();
  return out;
}

inline scene_t scene_message(const Scene& scene) {
  scene_t m{};
  m.name = scene.name;
  for (const SceneShape& s : scene.shapes) {
    shape_t sh{};
    sh.name = s.name;
    sh.type = s.type == SceneShape::Type::kBox ? shape_t::BOX : shape_t::CYLINDER;
    sh.pose = to_pose(s.pose.p, Eigen::Quaterniond(s.pose.R));
    sh.size[0] = s.type == SceneShape::Type::kBox ? s.size.x() : s.size.x();
    sh.size[1] = s.size.y();
    sh.size[2] = s.size.z();
    sh.friction = s.friction;
    m.shapes.push_back(sh);
  }
  m.num_shapes = static_cast<int32_t>(m.shapes.size());
  return m;
}

// The upward faces of the scene's upright boxes, counter-clockwise seen from above.
inline surface_map_t surface_message(const Scene& scene, int64_t utime) {
  surface_map_t m{};
  m.utime = utime;
  int64_t id = 100;
  for (const SceneShape& s : scene.shapes) {
    if (s.type != SceneShape::Type::kBox || s.pose.R.col(2).z() < 0.999) continue;
    support_surface_t f{};
    f.id = id++;
    const Vec3 top = s.pose.p + 0.5 * s.size.z() * Vec3::UnitZ();
    for (int k = 0; k < 3; ++k) f.centroid[k] = top[k];
    f.normal[2] = 1;
    const double hx = 0.5 * s.size.x(), hy = 0.5 * s.size.y();
    for (const auto& [x, y] : std::vector<std::pair<double, double>>{{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}}) {
      const Vec3 c = top + s.pose.R * Vec3(x, y, 0);
      f.boundary.push_back({c.x(), c.y(), c.z()});
    }
    f.num_points = 4;
    f.area = s.size.x() * s.size.y();
    f.observation_count = 1;
    m.surfaces.push_back(f);
  }
  m.num_surfaces = static_cast<int32_t>(m.surfaces.size());
  return m;
}

// Left and right steps on each surface's centre, 0.1 m either side.
inline footstep_plan_t footstep_message(const surface_map_t& map) {
  footstep_plan_t m{};
  m.status = footstep_plan_t::OK;
  for (const support_surface_t& s : map.surfaces) {
    for (int foot : {0, 1}) {
      footstep_t f{};
      f.foot = static_cast<int8_t>(foot);
      f.sole_pose = to_pose(Vec3(s.centroid[0], s.centroid[1] + (foot == 0 ? 0.1 : -0.1), s.centroid[2]),
                            Eigen::Quaterniond::Identity());
      f.surface_id = s.id;
      m.steps.push_back(f);
    }
  }
  m.num_steps = static_cast<int32_t>(m.steps.size());
  return m;
}

// `waypoints` over `duration` s: the CoM from (0, 0, 0.9) to (1, 0, 1.2), the joints at zero
// but the knees, two contact sets of two soles.
inline whole_body_plan_t plan_message(const Model& model, const std::string& model_hash, int waypoints,
                                      double duration) {
  whole_body_plan_t m{};
  m.status = whole_body_plan_t::OK;
  m.request_id = 7;
  m.model_hash = model_hash;
  m.joint_name = model.joint_names();
  m.num_joints = static_cast<int32_t>(m.joint_name.size());
  for (int s = 0; s < 2; ++s) {
    contact_set_t set{};
    for (const char* ee : {"l_sole", "r_sole"}) {
      contact_t c{};
      c.end_effector = ee;
      c.label = std::string(ee[0] == 'l' ? "L" : "R") + std::to_string(s + 1);
      c.frame = to_pose(Vec3(0.5 * s, ee[0] == 'l' ? 0.1 : -0.1, 0.18 * s), Eigen::Quaterniond::Identity());
      c.rect_min[0] = -0.1, c.rect_min[1] = -0.05, c.rect_max[0] = 0.12, c.rect_max[1] = 0.05;
      c.friction = 0.7;
      set.contacts.push_back(c);
    }
    set.num_contacts = 2;
    m.sequence.sets.push_back(set);
  }
  m.sequence.num_sets = 2;
  for (int i = 0; i < waypoints; ++i) {
    const double a = waypoints > 1 ? static_cast<double>(i) / (waypoints - 1) : 0;
    whole_body_waypoint_t w{};
    w.time = a * duration;
    w.contact_set = a < 0.5 ? 0 : 1;
    w.com_position[0] = a, w.com_position[2] = 0.9 + 0.3 * a;
    w.hip_orientation[0] = 1;
    w.joint_position.assign(m.joint_name.size(), 0.0);
    w.joint_velocity.assign(m.joint_name.size(), 0.0);
    for (size_t k = 0; k < m.joint_name.size(); ++k)
      if (m.joint_name[k].find("knee") != std::string::npos) w.joint_position[k] = 0.6 * a;
    w.num_joints = m.num_joints;
    m.waypoints.push_back(w);
  }
  m.num_waypoints = waypoints;
  return m;
}

// The robot at base x = `x`, its joints swinging with `t`.
inline robot_state_t state_message(const Model& model, int64_t utime, double x, double t) {
  robot_state_t s{};
  s.utime = utime;
  s.robot_name = model.name;
  s.base_pose = to_pose(Vec3(x, 0.0, 1.0), Eigen::Quaterniond::Identity());
  s.joint_name = model.joint_names();
  s.num_joints = static_cast<int32_t>(s.joint_name.size());
  for (size_t k = 0; k < s.joint_name.size(); ++k) s.joint_position.push_back(0.2 * std::sin(t + 0.3 * k));
  s.joint_velocity.assign(s.joint_name.size(), 0.0);
  s.joint_effort.assign(s.joint_name.size(), 0.0);
  s.imu.orientation[0] = 1;
  // the left sole on the scene's ground, the right on something the SCENE does not name
  for (const char* other : {"ground", "not_in_the_scene"}) {
    link_contact_t c{};
    c.link = other[0] == 'g' ? "l_foot" : "r_foot", c.other = other;
    c.position[0] = x, c.normal[2] = 1, c.normal_force = 300;
    s.link_contacts.push_back(c);
  }
  s.num_link_contacts = 2;
  return s;
}

// A 640 x 480 raw depth image of a wall 2 m ahead of a camera at (0, 0, 1.5) looking along +x.
inline depth_image_t depth_message(int64_t utime) {
  depth_image_t m{};
  m.utime = utime;
  m.camera_name = "head_camera_optical";
  m.width = 640, m.height = 480;
  m.fx = m.fy = 570.3, m.cx = 319.5, m.cy = 239.5;
  m.depth_unit = 0.001;
  m.encoding = depth_image_t::ENCODING_RAW_U16;
  Mat3 R;
  R.col(0) = Vec3(0, -1, 0), R.col(1) = Vec3(0, 0, -1), R.col(2) = Vec3(1, 0, 0);  // optical x right, y down, z ahead
  m.camera_pose = to_pose(Vec3(0, 0, 1.5), Eigen::Quaterniond(R));
  m.size = 640 * 480 * 2;
  m.data.resize(static_cast<size_t>(m.size));
  for (size_t i = 0; i < m.data.size(); i += 2)
    m.data[i] = static_cast<uint8_t>(2000 & 0xff), m.data[i + 1] = 2000 >> 8;
  return m;
}

inline controller_status_t controller_message(int64_t utime) {
  controller_status_t c{};
  c.utime = utime;
  c.mode = controller_status_t::BALANCING;
  c.plan_request_id = -1;
  c.phase = -1;
  c.contact_set = -1;
  return c;
}

}  // namespace mc::testing
