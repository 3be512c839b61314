// Task files of the contact planner: the shipped ones load, bad ones name the file and entry.
#include <gtest/gtest.h>

#include "task_file.hpp"

namespace mc {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_task(yaml, "t.yaml");
  } catch (const TaskError& e) {
    return e.what();
  }
  return "";
}

TEST(TaskFile, ShippedTasksLoad) {
  for (const char* name : {"stairs_paper", "stairs_building"}) {
    const Task t = load_task(std::string(MC_CONFIG_DIR) + "/tasks/" + name + ".yaml");
    EXPECT_EQ(t.scene, name);
    EXPECT_EQ(t.footsteps.size(), 6u);
    EXPECT_TRUE(t.footsteps[0].left);
    ASSERT_EQ(t.hands.size(), 1u);
    EXPECT_EQ(t.hands[0].along, "handrail");
    EXPECT_EQ(t.hands[0].x.size(), 3u);
  }
}

// The end-to-end demo's tasks: a goal stance on the top of the stairs of their scene, a hand
// hold on its rail, no footsteps (step_planner makes them).
TEST(TaskFile, ShippedEndToEndTasksHaveAGoalOnTheirScenesTopStep) {
  const struct {
    const char* name;
    double top;  // [m] height of the scene's highest tread
  } tasks[] = {{"stairs_building_approach", 0.6}, {"stairs_paper_approach", 0.15}};
  for (const auto& e : tasks) {
    const Task t = load_task(std::string(MC_CONFIG_DIR) + "/tasks/" + e.name + ".yaml");
    EXPECT_EQ(t.scene, e.name);
    EXPECT_TRUE(t.footsteps.empty()) << e.name;
    ASSERT_TRUE(t.has_goal) << e.name;
    EXPECT_NEAR(t.goal_position.z(), e.top, 1e-9) << e.name;
    ASSERT_EQ(t.hands.size(), 1u) << e.name;
    EXPECT_EQ(t.hands[0].along, "handrail") << e.name;
  }
}

TEST(TaskFile, BadEntriesNameFileAndEntry) {
  const std::string ok_step = "footsteps: [{foot: left, position: [0, 0, 0]}]\n";
  EXPECT_NE(error_of("scene: s\nfootsteps: [{foot: middle, position: [0, 0, 0]}]")
                .find("t.yaml: footsteps[0]: foot must be left or right, not 'middle'"),
            std::string::npos);
  EXPECT_NE(error_of("scene: s\nfootsteps: [{foot: left, position: [0, 0]}]").find("footsteps[0].position"),
            std::string::npos);
  EXPECT_NE(error_of("scene: s\nfootsteps: [{foot: left, position: [0, a, 0]}]").find("'a' is not a number"),
            std::string::npos);
  EXPECT_NE(error_of("scene: s\nfootsteps: [{foot: left, position: [0, 0, 0], yow: 1}]").find("unknown key 'yow'"),
            std::string::npos);
  EXPECT_NE(error_of("scene: s\nfootsteps: []").find("footsteps: expected a non-empty list"), std::string::npos);
  EXPECT_NE(error_of(ok_step).find("'scene' is missing"), std::string::npos);
  EXPECT_NE(error_of("scene: s\n" + ok_step + "hands: [{end_effector: l_grasp, x: [0.1]}]").find("hands[0]"),
            std::string::npos);
  EXPECT_NE(error_of("scene: [").find("t.yaml"), std::string::npos);
  EXPECT_NE(error_of("scene: s\n" + ok_step + "extra: 1").find("unknown key 'extra'"), std::string::npos);
  EXPECT_EQ(error_of("scene: s\n" + ok_step), "");
  EXPECT_THROW(load_task("/nonexistent/task.yaml"), TaskError);
  EXPECT_NE(error_of("scene: s\ngoal: {position: [1, 0]}").find("goal.position"), std::string::npos);
  EXPECT_NE(error_of("scene: s\ngoal: {position: [1, 0, 0], yaw: x}").find("goal.yaw: not a number"),
            std::string::npos);
}

// A task for FROM_FOOTSTEPS requests: hands and a goal, the footsteps left to the step planner.
TEST(TaskFile, HandsAndAGoalWithoutFootsteps) {
  const Task t = parse_task(
      "scene: s\nhands: [{end_effector: l_grasp, along: handrail, x: [0.2, 0.6]}]\n"
      "goal: {position: [1.35, 0, 0.6], yaw: 0.1}",
      "t.yaml");
  EXPECT_TRUE(t.footsteps.empty());
  ASSERT_EQ(t.hands.size(), 1u);
  ASSERT_TRUE(t.has_goal);
  EXPECT_EQ(t.goal_position, Vec3(1.35, 0, 0.6));
  EXPECT_DOUBLE_EQ(t.goal_yaw, 0.1);
}

// Full sole poses (a tilted surface) and hand candidates on rails of any direction.
TEST(TaskFile, TiltedSolesAndHandsAlongAnAxisOrEverySpacing) {
  const Task t = parse_task(
      "scene: s\nfootsteps: [{foot: right, position: [1, -0.1, 0.1], orientation: [0.9961947, 0, -0.0871557, 0]}]\n"
      "hands: [{end_effector: r_grasp, along: rail, s: [-0.4, 0.4]}, {end_effector: l_grasp, along: r2, spacing: "
      "0.25}]",
      "t.yaml");
  ASSERT_EQ(t.footsteps.size(), 1u);
  ASSERT_TRUE(t.footsteps[0].has_orientation);
  // 10 degrees about -y: the sole's z axis tilts toward +x... by exactly that angle
  EXPECT_NEAR(std::acos(t.footsteps[0].orientation(2, 2)), 10 * M_PI / 180, 1e-6);
  ASSERT_EQ(t.hands.size(), 2u);
  EXPECT_EQ(t.hands[0].s, (std::vector<double>{-0.4, 0.4}));
  EXPECT_DOUBLE_EQ(t.hands[1].spacing, 0.25);
  const std::string step = "scene: s\nfootsteps: [{foot: left, position: [0, 0, 0], ";
  EXPECT_NE(error_of(step + "yaw: 0, orientation: [1, 0, 0, 0]}]").find("give yaw or orientation, not both"),
            std::string::npos);
  EXPECT_NE(error_of(step + "orientation: [1, 1, 0, 0]}]").find("footsteps[0].orientation: not a unit quaternion"),
            std::string::npos);
  EXPECT_NE(error_of(step + "orientation: [0, 1, 0, 0]}]").find("rad from up"), std::string::npos);
  EXPECT_NE(error_of("scene: s\nhands: [{end_effector: l_grasp, along: r, x: [0.1], s: [0]}]")
                .find("hands[0]: needs exactly one of x, s and spacing"),
            std::string::npos);
  EXPECT_NE(error_of("scene: s\nhands: [{end_effector: l_grasp, along: r, spacing: 0.01}]")
                .find("hands[0].spacing: at least 0.05 m"),
            std::string::npos);
}

}  // namespace
}  // namespace mc
