// Stances on the way to a goal the map does not show yet (subgoal.hpp): the perceived surfaces
// nearer the goal by the minimum progress, nearest to the goal first, none that would go back.
#include <gtest/gtest.h>

#include <cmath>

#include "mc/steps/subgoal.hpp"

namespace mc {
namespace {

TEST(Subgoal, TheSurfacesNearerTheGoalNearestFirst) {
  // The first view of a staircase: the ground, treads 1 and 2, a steep riser seen as a surface,
  // a scrap too small to stand on, and a tread-sized surface behind the robot.
  const std::vector<SurfaceSummary> map = {
      {1, Vec3(0.2, 0, 0), Vec3::UnitZ(), 6.0},      {2, Vec3(0.39, 0, 0.15), Vec3::UnitZ(), 0.28},
      {3, Vec3(0.67, 0, 0.30), Vec3::UnitZ(), 0.28}, {4, Vec3(0.9, 0, 0.3), Vec3(std::sin(0.6), 0, std::cos(0.6)), 0.3},
      {5, Vec3(0.8, 0.1, 0.3), Vec3::UnitZ(), 0.01}, {6, Vec3(-1.5, 0, 0.1), Vec3::UnitZ(), 0.3}};
  Pose goal;
  goal.p = Vec3(1.35, 0, 0.6);
  goal.R = Eigen::AngleAxisd(0.1, Vec3::UnitZ()).toRotationMatrix();
  const Vec3 stance(-0.75, 0, 0);
  const std::vector<Subgoal> s = subgoals_toward(map, stance, goal);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].surface_id, 3);  // tread 2 first
  EXPECT_EQ(s[1].surface_id, 2);
  EXPECT_EQ(s[2].surface_id, 1);  // the ground's centroid is nearer the goal than the robot
  EXPECT_NEAR(s[0].distance_to_goal, 0.68, 1e-12);
  EXPECT_EQ(s[0].stance.p, Vec3(0.67, 0, 0.30));
  EXPECT_TRUE(s[0].stance.R.isApprox(goal.R)) << "the goal's heading";
  // From tread 2 itself, nothing is nearer the goal by 0.1 m but what is not on the map yet.
  EXPECT_TRUE(subgoals_toward(map, Vec3(0.67, 0, 0.30), goal).empty());
}

}  // namespace
}  // namespace mc
