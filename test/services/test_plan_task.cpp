// contact_planner's task from a scene and its task file (plan_task.cpp): a sole on a tilted
// surface keeps its full pose and stands on that surface's plane; hand candidates lie on a rail
// of any direction, given along its axis, every spacing, or where it crosses world x.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>

#include "crouched_start.hpp"
#include "mc/convert/geometry.hpp"
#include "mc/convert/scene.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "plan_task.hpp"

namespace mc {
namespace {

const Model& toro() {
  static const Model m = load_urdf_file(std::string(MC_CONFIG_DIR) + "/robots/toro/toro.urdf");
  return m;
}

shape_t shape(const std::string& name, int8_t type, const Pose& pose, const Vec3& size) {
  shape_t s{};
  s.name = name, s.type = type, s.pose = convert::to_msg(pose), s.friction = 0.8;
  for (int k = 0; k < 3; ++k) s.size[k] = size[k];
  return s;
}

// The ground, a ramp of 10 degrees up along x whose top passes through (1, -0.095, 0.1), and a
// rail along -y (0.5, 0.4, 1.0), 1 m long.
scene_t scene() {
  scene_t s{};
  s.name = "tilted";
  Pose ground;
  ground.p = Vec3(0, 0, -0.05);
  s.shapes.push_back(shape("ground", shape_t::BOX, ground, Vec3(20, 20, 0.1)));
  Pose ramp;
  ramp.R = Eigen::AngleAxisd(-10 * M_PI / 180, Vec3::UnitY()).toRotationMatrix();
  ramp.p = Vec3(1, -0.095, 0.1) - 0.05 * ramp.R.col(2);
  s.shapes.push_back(shape("ramp", shape_t::BOX, ramp, Vec3(1, 1, 0.1)));
  Pose rail;
  rail.R = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()).toRotationMatrix();  // its axis along -y
  rail.p = Vec3(0.5, 0.4, 1.0);
  s.shapes.push_back(shape("rail", shape_t::CYLINDER, rail, Vec3(0.02, 0.02, 1.0)));
  s.shapes.back().graspable = true;
  s.num_shapes = static_cast<int32_t>(s.shapes.size());
  return s;
}

convert::RobotState standing(const Model& m) {
  convert::RobotState s;
  s.config = testing::crouched_configuration(m);
  return s;
}

PlanTask task_of(const std::string& hands) {
  const std::string dir = std::filesystem::temp_directory_path() / "mc_test_plan_task";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/tilted.yaml")
      << "scene: tilted\nfootsteps:\n"
         "  - {foot: right, position: [1, -0.095, 0.1], orientation: [0.9961947, 0, -0.0871557, 0]}\n"
      << "hands: [" << hands << "]\n";
  const Model& m = toro();
  const scene_t s = scene();
  const CollisionChecker checker(m, convert::to_obstacles(s), Configuration::neutral(m));
  contact_plan_request_t request{};
  request.mode = contact_plan_request_t::FROM_SCENE;
  FootContactOptions o;
  o.sequence.hand_reach = 2.0;  // every candidate within reach: the test is about where they are
  return make_plan_task(m, checker, s, standing(m), request, dir, o);
}

std::vector<Vec3> hand_points(const PlanTask& t) {
  std::vector<Vec3> out;
  for (const ContactSet& set : t.sequence)
    for (const Contact& c : set)
      if (c.type == Contact::Type::kBilateral) out.push_back(c.pose.p);
  return out;
}

TEST(PlanTask, ATiltedSoleKeepsItsPoseAndStandsOnTheRamp) {
  const PlanTask t = task_of("{end_effector: l_grasp, along: rail, s: [-0.3, 0.3]}");
  ASSERT_EQ(t.error, "");
  const Contact* found = nullptr;
  for (const Contact& c : t.sequence.back())
    if (c.label == "R2") found = &c;
  ASSERT_NE(found, nullptr);
  const Contact& step = *found;
  EXPECT_LT((step.pose.p - Vec3(1, -0.095, 0.1)).norm(), 1e-12);
  EXPECT_NEAR(step.pose.R.col(2).dot(Vec3(-std::sin(10 * M_PI / 180), 0, std::cos(10 * M_PI / 180))), 1.0, 1e-6);
  // the ramp's friction (0.8 x the margin), not a default
  EXPECT_NEAR(step.friction, FootContactOptions{}.friction_margin * 0.8, 1e-12);
}

TEST(PlanTask, HandCandidatesLieOnARailAcrossWorldX) {
  // s: from the rail's centre along its axis (-y)
  std::vector<Vec3> p = hand_points(task_of("{end_effector: l_grasp, along: rail, s: [-0.3, 0.3]}"));
  ASSERT_FALSE(p.empty());
  int targets = 0;
  for (const ContactSet& set : task_of("{end_effector: l_grasp, along: rail, s: [0.3]}").sequence)
    for (const Contact& c : set)
      if (c.type == Contact::Type::kBilateral) {
        EXPECT_EQ(c.target, "rail");
        ++targets;
      }
  EXPECT_GT(targets, 0);
  for (const Vec3& h : p) {
    EXPECT_NEAR(h.x(), 0.5, 1e-9);
    EXPECT_NEAR(h.z(), 1.0, 1e-9);
    EXPECT_TRUE(std::fabs(h.y() - 0.7) < 1e-9 || std::fabs(h.y() - 0.1) < 1e-9) << h.transpose();
  }
  // spacing: on the axis, 0.1 m inside its ends
  p = hand_points(task_of("{end_effector: l_grasp, along: rail, spacing: 0.2}"));
  ASSERT_FALSE(p.empty());
  for (const Vec3& h : p) {
    EXPECT_NEAR(h.x(), 0.5, 1e-9);
    EXPECT_NEAR(h.z(), 1.0, 1e-9);
    EXPECT_LE(std::fabs(h.y() - 0.4), 0.4 + 1e-9);
  }
  // x: the axis never crosses another world x
  EXPECT_NE(task_of("{end_effector: l_grasp, along: rail, x: [0.5]}").error.find("runs across world x"),
            std::string::npos);
  EXPECT_NE(task_of("{end_effector: l_grasp, along: rail, s: [0.6]}").error.find("beyond its ends"), std::string::npos);
  EXPECT_NE(task_of("{end_effector: l_grasp, along: ramp, s: [0]}").error.find("not a cylinder"), std::string::npos);
}

// A FROM_FOOTSTEPS request without hand candidates, on a scene without a task file: candidates
// along its graspable cylinder for the hand on the rail's side, naming the rail as their target.
TEST(PlanTask, WithoutCandidatesTheHandOnItsSideHoldsTheGraspableRail) {
  const Model& m = toro();
  const std::string dir = std::filesystem::temp_directory_path() / "mc_test_plan_task_none";
  std::filesystem::create_directories(dir);
  contact_plan_request_t request{};
  request.mode = contact_plan_request_t::FROM_FOOTSTEPS;
  footstep_t step{};
  step.foot = footstep_t::LEFT;
  step.sole_pose = convert::to_msg(Pose{Mat3::Identity(), Vec3(0.3, 0.095, 0)});
  request.footsteps = {step};
  request.num_footsteps = 1;
  FootContactOptions o;
  o.sequence.hand_reach = 2.0;
  for (const double rail_y : {0.4, -0.4}) {
    scene_t s = scene();
    s.shapes[2].pose.position[1] = rail_y;
    const CollisionChecker checker(m, convert::to_obstacles(s), Configuration::neutral(m));
    const PlanTask t = make_plan_task(m, checker, s, standing(m), request, dir, o);
    ASSERT_EQ(t.error, "");
    int hands = 0;
    for (const ContactSet& set : t.sequence)
      for (const Contact& c : set)
        if (c.type == Contact::Type::kBilateral) {
          ++hands;
          EXPECT_EQ(c.end_effector, rail_y > 0 ? "l_grasp" : "r_grasp");
          EXPECT_EQ(c.target, "rail");
          EXPECT_NEAR(c.pose.p.x(), 0.5, 1e-9);
          EXPECT_LE(std::fabs(c.pose.p.y() - rail_y), 0.4 + 1e-9);
        }
    EXPECT_GT(hands, 0) << "rail at y " << rail_y;
  }
  // not graspable: no candidates
  scene_t s = scene();
  s.shapes[2].graspable = false;
  const CollisionChecker checker(m, convert::to_obstacles(s), Configuration::neutral(m));
  const PlanTask t = make_plan_task(m, checker, s, standing(m), request, dir, o);
  ASSERT_EQ(t.error, "");
  for (const ContactSet& set : t.sequence)
    for (const Contact& c : set) EXPECT_EQ(c.type, Contact::Type::kUnilateral);
}

}  // namespace
}  // namespace mc
