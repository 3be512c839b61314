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
  // Without boundaries (a map that gives none), each stance is at its surface's centroid.
  auto at = [](int64_t id, const Vec3& c, const Vec3& n, double area) {
    SurfaceSummary s;
    s.id = id, s.centroid = c, s.normal = n, s.area = area;
    return s;
  };
  const std::vector<SurfaceSummary> map = {at(1, Vec3(0.2, 0, 0), Vec3::UnitZ(), 6.0),
                                           at(2, Vec3(0.39, 0, 0.15), Vec3::UnitZ(), 0.28),
                                           at(3, Vec3(0.67, 0, 0.30), Vec3::UnitZ(), 0.28),
                                           at(4, Vec3(0.9, 0, 0.3), Vec3(std::sin(0.6), 0, std::cos(0.6)), 0.3),
                                           at(5, Vec3(0.8, 0.1, 0.3), Vec3::UnitZ(), 0.01),
                                           at(6, Vec3(-1.5, 0, 0.1), Vec3::UnitZ(), 0.3)};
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

// A rectangle [x0, x1] x [y0, y1] at height z, counter-clockwise from above.
SurfaceSummary rectangle(int64_t id, double x0, double x1, double y0, double y1, double z) {
  SurfaceSummary s;
  s.id = id;
  s.centroid = Vec3(0.5 * (x0 + x1), 0.5 * (y0 + y1), z);
  s.area = (x1 - x0) * (y1 - y0);
  s.boundary = {Vec3(x0, y0, z), Vec3(x1, y0, z), Vec3(x1, y1, z), Vec3(x0, y1, z)};
  return s;
}

TEST(Subgoal, ATreadSeenWholeIsStoodOnItsMiddleLineWhereTheWayCrossesIt) {
  // tread 1 of a 1 m wide staircase, 0.28 m deep: too narrow for the 0.15 m margin, so the
  // middle line (clearance 0.14 m, within the 1 cm grid); the way to the goal runs along y = 0.1
  const SurfaceSummary tread = rectangle(2, 0.25, 0.53, -0.5, 0.5, 0.15);
  const Vec3 p = stance_point_on(tread, Vec3(-0.75, 0.1, 0), Vec3(1.35, 0.1, 0.6), 0.15);
  EXPECT_NEAR(p.x(), 0.39, 0.011);
  EXPECT_NEAR(p.y(), 0.1, 0.011);
  EXPECT_DOUBLE_EQ(p.z(), 0.15);
}

TEST(Subgoal, ATreadCutByTheImageBorderIsStoodOnItsSeenPartNearestTheWay) {
  // only y in [-0.5, -0.1] of tread 2 is in view: its centroid is 0.3 m off the way, the stance
  // 0.13 to 0.14 m inside the seen part's edge at y = -0.1 (the part is 0.28 m deep)
  const SurfaceSummary seen = rectangle(3, 0.53, 0.81, -0.5, -0.1, 0.30);
  const Vec3 p = stance_point_on(seen, Vec3(-0.75, 0, 0), Vec3(1.35, 0, 0.6), 0.15);
  EXPECT_NEAR(p.x(), 0.67, 0.011);
  EXPECT_GE(-0.1 - p.y(), 0.13 - 1e-9);
  EXPECT_LE(-0.1 - p.y(), 0.15);
}

TEST(Subgoal, TheGroundBeforeAStaircaseIsStoodOnAMarginBeforeItsFirstRiser) {
  // 2.25 m x 3 m: a grid of about 4 cm; the margin fits, so the point nearest the goal with it
  const SurfaceSummary ground = rectangle(1, -2.0, 0.25, -1.5, 1.5, 0.0);
  const Vec3 p = stance_point_on(ground, Vec3(-1.0, 0, 0), Vec3(1.35, 0, 0.6), 0.15);
  const double cell = std::sqrt(2.25 * 3.0 / 4000.0);
  EXPECT_LE(p.x(), 0.25 - 0.15 + 1e-9);
  EXPECT_GE(p.x(), 0.25 - 0.15 - cell);
  EXPECT_LE(std::fabs(p.y()), cell);
  // and the subgoal on it is that point, nearer the goal than the robot by more than 1 m
  Pose goal;
  goal.p = Vec3(1.35, 0, 0.6);
  const std::vector<Subgoal> s = subgoals_toward({ground}, Vec3(-1.0, 0, 0), goal);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].stance.p, p);
  EXPECT_NEAR(s[0].distance_to_goal, (p - goal.p).head<2>().norm(), 1e-12);
}

TEST(Subgoal, AStancePointOnATiltedSurfaceIsOnItsPlane) {
  // a ramp rising 0.2 m per metre along x, centroid at (1, 0, 0.2)
  SurfaceSummary ramp = rectangle(4, 0.5, 1.5, -0.5, 0.5, 0.0);
  ramp.normal = Vec3(-0.2, 0, 1).normalized();
  ramp.centroid.z() = 0.2;
  for (Vec3& b : ramp.boundary) b.z() = 0.2 + 0.2 * (b.x() - 1.0);
  const Vec3 p = stance_point_on(ramp, Vec3(0, 0, 0), Vec3(3, 0, 0.6), 0.15);
  EXPECT_NEAR(p.x(), 1.35, 0.02);
  EXPECT_NEAR(p.z(), 0.2 + 0.2 * (p.x() - 1.0), 1e-12);
}

TEST(Subgoal, NoPolygonMeansTheCentroid) {
  SurfaceSummary s = rectangle(5, 0, 1, 0, 1, 0.3);
  s.boundary.resize(2);
  EXPECT_EQ(stance_point_on(s, Vec3(-1, 0, 0), Vec3(2, 0, 0), 0.15), s.centroid);
}

}  // namespace
}  // namespace mc

namespace mc {
namespace {

// The paper's stairs seen in part: the ground and treads 1 and 2, not tread 3 where the goal is.
TEST(Subgoal, AGoalIsOnTheMapOnlyOnASurfaceAtItsHeight) {
  const std::vector<SurfaceSummary> seen = {rectangle(1, -2, 0.25, -2, 2, 0.0),
                                            rectangle(2, 0.25, 0.47, -0.35, 0.35, 0.05),
                                            rectangle(3, 0.47, 0.69, -0.35, 0.35, 0.10)};
  const double tol = 0.04;
  EXPECT_FALSE(goal_on_map(seen, Vec3(0.80, 0, 0.15), tol)) << "tread 3 is not seen yet";
  EXPECT_TRUE(goal_on_map(seen, Vec3(0.58, 0, 0.10), tol)) << "on tread 2";
  EXPECT_FALSE(goal_on_map(seen, Vec3(0.58, 0, 0.16), tol)) << "above tread 2 by more than the tolerance";
  EXPECT_TRUE(goal_on_map(seen, Vec3(0.71, 0, 0.10), tol)) << "2 cm beyond tread 2's edge, within the tolerance";
  EXPECT_FALSE(goal_on_map(seen, Vec3(0.75, 0, 0.10), tol)) << "6 cm beyond it";
  std::vector<SurfaceSummary> with_tread_3 = seen;
  with_tread_3.push_back(rectangle(4, 0.69, 0.91, -0.35, 0.35, 0.15));
  EXPECT_TRUE(goal_on_map(with_tread_3, Vec3(0.80, 0, 0.15), tol));
  EXPECT_FALSE(goal_on_map({}, Vec3(0.80, 0, 0.15), tol)) << "an empty map holds nothing";
}

}  // namespace
}  // namespace mc
