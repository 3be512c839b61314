#include "mc/families/terrain_problem.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "mc/collision/support_solid.hpp"
#include "mc/model/kinematics.hpp"

namespace mc {

namespace {

// The soles' midpoint and mean heading of a stance.
void stance_frame(const Pose& left, const Pose& right, Vec3& mid, double& yaw) {
  mid = 0.5 * (left.p + right.p);
  const double a = yaw_of(left), b = yaw_of(right);
  yaw = a + 0.5 * std::remainder(b - a, 2 * M_PI);
}

Contact sole_contact(const std::string& frame, const std::string& label, const Pose& pose,
                     const TerrainProblemOptions& o) {
  Contact c;
  c.end_effector = frame, c.label = label, c.pose = pose;
  c.friction = o.friction_margin * o.friction;
  c.torsional_friction = o.torsional_friction, c.min_normal_force = o.min_normal_force;
  c.rect_min = o.sole_min, c.rect_max = o.sole_max;
  return c;
}

}  // namespace

std::vector<Obstacle> terrain_obstacles(const TerrainCase& t, const TerrainProblemOptions& o, std::string& error) {
  std::vector<Obstacle> out;
  double lowest = 1e300;
  for (const StepSurface& s : t.surfaces)
    for (const Vec3& p : s.polygon) lowest = std::min(lowest, p.z());
  SupportSolidOptions solid;
  solid.bottom_z = lowest - o.floor_thickness;
  for (const StepSurface& s : t.surfaces) {
    Obstacle box;
    if (const std::string why = support_solid(s.polygon, s.centroid, s.normal, solid, box); !why.empty()) {
      error = "surface " + std::to_string(s.id) + ": " + why;
      return {};
    }
    box.name = "surface_" + std::to_string(s.id);
    out.push_back(box);
  }
  for (size_t k = 0; k < t.rails.size(); ++k) {
    const TerrainRail& r = t.rails[k];
    Obstacle rail;
    rail.name = "rail_" + std::to_string(k + 1);
    rail.type = Obstacle::Type::kCylinder;
    rail.pose.p = 0.5 * (r.a + r.b);
    rail.pose.R = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), r.b - r.a).toRotationMatrix();
    rail.size = Vec3(r.radius, r.radius, (r.b - r.a).norm());
    out.push_back(rail);
  }
  return out;
}

ComConfiguration place_standing(const Model& model, const ComConfiguration& standing, const Pose& left,
                                const Pose& right, const TerrainProblemOptions& o) {
  Data data(model);
  forward_kinematics(model, data, from_com_configuration(model, data, standing));
  Vec3 from_mid, to_mid;
  double from_yaw, to_yaw;
  stance_frame(frame_pose(model, data, model.frame(o.left_sole)), frame_pose(model, data, model.frame(o.right_sole)),
               from_mid, from_yaw);
  stance_frame(left, right, to_mid, to_yaw);
  const Mat3 R = Eigen::AngleAxisd(to_yaw - from_yaw, Vec3::UnitZ()).toRotationMatrix();
  ComConfiguration y = standing;
  y.com = R * (standing.com - from_mid) + to_mid;
  y.base_rotation = R * standing.base_rotation;
  return y;
}

TerrainProblem terrain_problem(const Model& model, const TerrainCase& t, const std::vector<FootPlacement>& steps,
                               const ComConfiguration& standing, const TerrainProblemOptions& o) {
  TerrainProblem out;
  for (const std::string& f : {o.left_sole, o.right_sole, o.left_hand, o.right_hand})
    if (model.frame_index(f) < 0) return out.error = "the model has no frame '" + f + "'", out;
  out.obstacles = terrain_obstacles(t, o, out.error);
  if (!out.error.empty()) return out;
  out.start = place_standing(model, standing, t.start_left, t.start_right, o);

  // The soles where the robot stands: position and heading, z up (as contact_planner takes them).
  Data data(model);
  forward_kinematics(model, data, from_com_configuration(model, data, out.start));
  for (const bool left : {true, false}) {
    const std::string& frame = left ? o.left_sole : o.right_sole;
    Pose X = frame_pose(model, data, model.frame(frame));
    X.R = Eigen::AngleAxisd(yaw_of(X), Vec3::UnitZ()).toRotationMatrix();
    out.initial.push_back(sole_contact(frame, left ? "L1" : "R1", X, o));
  }
  int count[2] = {1, 1};
  for (const FootPlacement& f : steps) {
    const bool left = f.foot == Foot::kLeft;
    out.footsteps.push_back(sole_contact(left ? o.left_sole : o.right_sole,
                                         (left ? "L" : "R") + std::to_string(++count[left ? 0 : 1]), f.sole, o));
  }
  for (size_t k = 0; k < t.rails.size(); ++k) {
    const TerrainRail& r = t.rails[k];
    for (Contact c : rail_grasps(r.a, r.b, r.side == "left" ? o.left_hand : o.right_hand, o.grasp_spacing,
                                 o.grasp_end_margin, static_cast<int>(out.hands.size()) + 1)) {
      c.target = out.obstacles[t.surfaces.size() + k].name;
      out.hands.push_back(c);
    }
  }
  out.sequence = build_contact_sequence(out.initial, out.footsteps, out.hands, o.sequence);
  end_on_the_feet(out.sequence);  // as a plan of contact_planner from footsteps does
  if (const std::string err = check_sequence(out.sequence); !err.empty()) out.error = "invalid sequence: " + err;
  return out;
}

}  // namespace mc
