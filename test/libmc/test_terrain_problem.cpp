// The planner's terrain families (issue 15) as multi-contact problems: the generator's wider
// ranges and rails, hand candidates along rails of any direction, the solids of the surfaces,
// the standing robot placed on a case's start, and whole plans on a railed staircase and up a
// ramp at the cases' random headings, each checked waypoint by waypoint by the independent
// validator.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>
#include <set>

#include "mc/families/terrain_problem.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/plan/sequence_planner.hpp"
#include "model_fixtures.hpp"
#include "plan_validator.hpp"
#include "stairs_fixture.hpp"

namespace mc {
namespace {

using testing::toro;

Vec3 way_of(const TerrainCase& t) {
  Vec3 w = t.goal.p - 0.5 * (t.start_left.p + t.start_right.p);
  w.z() = 0;
  return w.normalized();
}

TEST(TerrainFamily, PlannerStairsDrawRailsOnEitherSideAboveTheNoses) {
  const TerrainRanges r = planner_terrain_ranges();
  std::set<std::string> kinds;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    const TerrainCase t = make_terrain("stairs", seed, r);
    const Vec3 way = way_of(t), left = Vec3::UnitZ().cross(way);
    std::string kind;
    for (const TerrainRail& rail : t.rails) {
      kind += rail.side;
      // along the way, on its side, beyond the treads (1 m wide about the way's centre line)
      Vec3 along = rail.b - rail.a;
      along.z() = 0;
      EXPECT_NEAR(along.normalized().dot(way), 1.0, 1e-9) << t.description;
      const double side = (rail.a - t.start_left.p).dot(left) + 0.1;  // from the centre line
      EXPECT_NEAR(side, (rail.side == "left" ? 1 : -1) * (0.5 + r.rail_offset), 1e-6) << t.description;
      // above each tread's centre by rail_height and half a rise (the noses' line runs half a
      // rise above the treads' centres): surfaces 1 .. n are the treads
      for (size_t i = 1; i + 1 < t.surfaces.size(); ++i) {
        const Vec3 c = t.surfaces[i].centroid;
        const Vec3 on_rail = rail.a + (c - rail.a).dot(along.normalized()) / along.norm() * (rail.b - rail.a);
        const double above = on_rail.z() - c.z();
        EXPECT_GE(above, r.rail_height + 0.5 * r.rise_min - 1e-9) << t.description;
        EXPECT_LE(above, r.rail_height + 0.5 * r.rise_max + 1e-9) << t.description;
      }
    }
    kinds.insert(kind.empty() ? "none" : kind);
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"none", "left", "right", "leftright"}));
  // The step planner's families stay as they were: no rails.
  EXPECT_TRUE(make_terrain("stairs", 3).rails.empty());
}

TEST(TerrainFamily, DebrisBlocksTurnAndStonesShiftUnderThePlannerRanges) {
  const TerrainCase d = make_terrain("debris", 2, planner_terrain_ranges());
  int turned = 0;
  for (const StepSurface& s : d.surfaces) {
    ASSERT_EQ(s.polygon.size(), 4u);
    const Vec3 e = s.polygon[1] - s.polygon[0], way = way_of(d);
    turned += std::fabs(e.normalized().dot(way)) < 0.99;         // an edge not along the way
    EXPECT_NEAR(e.dot(s.polygon[3] - s.polygon[0]), 0.0, 1e-9);  // still a rectangle
  }
  EXPECT_GE(turned, 5);
  for (const StepSurface& s : make_terrain("ramp", 4, planner_terrain_ranges()).surfaces)
    EXPECT_LE(std::acos(s.normal.z()), 15 * M_PI / 180 + 1e-9);
}

TEST(RailGrasps, EvenlySpacedOnTheAxisOfARailOfAnyDirection) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int k = 0; k < 20; ++k) {
    const Vec3 a(u(rng), u(rng), 1 + 0.2 * u(rng)), b = a + Vec3(u(rng), u(rng), 0.3 * u(rng));
    const double length = (b - a).norm();
    const std::vector<Contact> g = rail_grasps(a, b, "r_grasp", 0.2, 0.1, 4);
    if (length < 0.2) {
      EXPECT_TRUE(g.empty());
      continue;
    }
    ASSERT_FALSE(g.empty());
    EXPECT_EQ(g.size(), static_cast<size_t>(std::floor((length - 0.2) / 0.2 + 1e-9)) + 1);
    const Vec3 axis = (b - a) / length;
    for (size_t i = 0; i < g.size(); ++i) {
      EXPECT_EQ(g[i].type, Contact::Type::kBilateral);
      EXPECT_EQ(g[i].end_effector, "r_grasp");
      EXPECT_EQ(g[i].label, "H" + std::to_string(4 + i));
      const Vec3 d = g[i].pose.p - a;
      EXPECT_LT((d - d.dot(axis) * axis).norm(), 1e-12);  // on the axis
      EXPECT_GE(d.dot(axis), 0.1 - 1e-9);
      EXPECT_LE(d.dot(axis), length - 0.1 + 1e-9);
      if (i > 0) {
        EXPECT_NEAR((g[i].pose.p - g[i - 1].pose.p).norm(), 0.2, 1e-12);
      }
    }
    // centred between the margins
    EXPECT_NEAR((g.front().pose.p - a).norm(), (b - g.back().pose.p).norm(), 1e-9);
  }
}

// Every corner of a surface lies on its solid's top face; the solids reach below the lowest
// surface; a rail's cylinder has its axis.
TEST(TerrainProblem, SolidsCarryTheSurfacesOnTheirTopFacesAndRailsTheirAxes) {
  for (const std::string family : {"debris", "ramp", "stairs"}) {
    TerrainCase t;
    for (uint64_t seed = 1; t.rails.empty() || family != "stairs"; ++seed) {
      t = make_terrain(family, seed, planner_terrain_ranges());
      if (family != "stairs") break;
    }
    std::string error;
    const TerrainProblemOptions o;
    const std::vector<Obstacle> obstacles = terrain_obstacles(t, o, error);
    ASSERT_EQ(error, "");
    ASSERT_EQ(obstacles.size(), t.surfaces.size() + t.rails.size());
    double lowest = 1e9;
    for (const StepSurface& s : t.surfaces)
      for (const Vec3& p : s.polygon) lowest = std::min(lowest, p.z());
    for (size_t i = 0; i < t.surfaces.size(); ++i) {
      const Obstacle& box = obstacles[i];
      EXPECT_EQ(box.type, Obstacle::Type::kBox);
      for (const Vec3& p : t.surfaces[i].polygon) {
        const Vec3 local = box.pose.R.transpose() * (p - box.pose.p);
        EXPECT_NEAR(local.z(), 0.5 * box.size.z(), 1e-6) << family << " surface " << i;
        EXPECT_LE(std::fabs(local.x()), 0.5 * box.size.x() + 1e-6);
        EXPECT_LE(std::fabs(local.y()), 0.5 * box.size.y() + 1e-6);
      }
      const Vec3 down = box.pose.p - box.pose.R.col(2) * 0.5 * box.size.z();
      EXPECT_LE(down.z(), lowest - o.floor_thickness + 0.05) << family;  // tilted boxes end near it
    }
    for (size_t k = 0; k < t.rails.size(); ++k) {
      const Obstacle& c = obstacles[t.surfaces.size() + k];
      EXPECT_EQ(c.type, Obstacle::Type::kCylinder);
      const Vec3 axis = (t.rails[k].b - t.rails[k].a).normalized();
      EXPECT_NEAR(std::fabs(c.pose.R.col(2).dot(axis)), 1.0, 1e-9);
      EXPECT_NEAR(c.size.z(), (t.rails[k].b - t.rails[k].a).norm(), 1e-9);
      EXPECT_LT((c.pose.p - 0.5 * (t.rails[k].a + t.rails[k].b)).norm(), 1e-12);
    }
  }
}

TEST(TerrainProblem, TheStandingRobotIsPlacedOnTheStartSoles) {
  const Model& m = toro();
  const TerrainProblemOptions o;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const TerrainCase t = make_terrain("stones", seed, planner_terrain_ranges());
    const ComConfiguration y = place_standing(m, testing::crouched_start(m), t.start_left, t.start_right, o);
    Data d(m);
    forward_kinematics(m, d, from_com_configuration(m, d, y));
    const Pose l = frame_pose(m, d, m.frame(o.left_sole)), r = frame_pose(m, d, m.frame(o.right_sole));
    EXPECT_LT((0.5 * (l.p + r.p) - 0.5 * (t.start_left.p + t.start_right.p)).norm(), 1e-9);
    // same heading, soles level, the left sole on the left
    EXPECT_NEAR(l.R.col(0).dot(t.start_left.R.col(0)), 1.0, 1e-9);
    EXPECT_NEAR(l.R.col(2).z(), 1.0, 1e-9);
    EXPECT_GT((l.p - r.p).dot(t.start_left.R.col(1)), 0.15);
  }
}

// Footsteps by a simple rule, for plans that need no capability map: both soles side by side
// (0.1 m from the way's centre line) at each given distance along the way, placed by
// has_support() (a sole on a ramp follows it).
std::vector<FootPlacement> side_by_side(const TerrainCase& t, const std::vector<double>& along) {
  const Vec3 start = 0.5 * (t.start_left.p + t.start_right.p), way = way_of(t), left = Vec3::UnitZ().cross(way);
  const double yaw = std::atan2(way.y(), way.x());
  const SupportIndex index(t.surfaces, 0.3);
  Footprint foot;
  foot.length = 0.2, foot.width = 0.1, foot.margin = 0.0;
  std::vector<FootPlacement> steps;
  for (double s : along)
    for (const Foot f : {Foot::kLeft, Foot::kRight}) {
      const Vec3 p = start + s * way + (f == Foot::kLeft ? 0.1 : -0.1) * left;
      Placement at;
      if (!index.has_support(p.x(), p.y(), yaw, -1, 2, foot, at)) return {};
      steps.push_back({f, at.sole, at.surface_id});
    }
  return steps;
}

void plan_and_check(const TerrainCase& t, const std::vector<FootPlacement>& steps, bool expect_hand) {
  const Model& m = toro();
  const TerrainProblem problem = terrain_problem(m, t, steps, testing::crouched_start(m), TerrainProblemOptions{});
  ASSERT_EQ(problem.error, "");
  CollisionChecker checker(m, problem.obstacles, Configuration::neutral(m));
  checker.set_sole_rectangle(TerrainProblemOptions{}.sole_min, TerrainProblemOptions{}.sole_max);
  SequencePlanOptions o;
  o.stance = testing::toro_stance_options();
  const SequencePlan plan = plan_sequence(m, &checker, problem.sequence, problem.start, o);
  ASSERT_TRUE(plan.ok) << t.description << ": " << plan.message;
  const testing::PlanCheck check = testing::check_plan(m, checker, plan);
  EXPECT_EQ(check.error, "") << t.description;
  bool hand = false;
  for (const ContactSet& s : plan.sequence)
    for (const Contact& c : s) hand |= c.type == Contact::Type::kBilateral;
  EXPECT_EQ(hand, expect_hand) << t.description;
  // The last stance is the last footsteps'.
  for (const Contact& c : plan.sequence.back())
    EXPECT_LT((c.pose.p - (c.end_effector == "l_sole" ? steps[steps.size() - 2] : steps.back()).sole.p).norm(), 1e-9);
}

// The first staircase of the planner's family with one rail and rises of at most 0.12 m (the
// rule puts both feet on every tread): a rail at the case's heading and inclination.
TEST(TerrainProblem, PlansAStaircaseWithARailAtTheCasesHeading) {
  const TerrainRanges r = planner_terrain_ranges();
  for (uint64_t seed = 1; seed < 200; ++seed) {
    const TerrainCase t = make_terrain("stairs", seed, r);
    if (t.rails.size() != 1 || t.description.find("up") == std::string::npos) continue;
    // the treads: surfaces 2 .. n + 1 (the ground first, the landing last)
    std::vector<double> along;
    const Vec3 start = 0.5 * (t.start_left.p + t.start_right.p);
    double rise = 0;
    for (size_t i = 1; i + 1 < t.surfaces.size(); ++i) {
      along.push_back((t.surfaces[i].centroid - start).dot(way_of(t)));
      rise = t.surfaces[i].centroid.z() - (i > 1 ? t.surfaces[i - 1].centroid.z() : 0.0);
    }
    if (rise > 0.12) continue;
    // a step on the ground first (the first tread's centre is 0.41-0.48 m ahead), then two
    // treads: short enough for the test, and the rail is used on each step
    along.resize(2);
    along.insert(along.begin(), 0.12);
    const std::vector<FootPlacement> steps = side_by_side(t, along);
    ASSERT_FALSE(steps.empty()) << t.description;
    plan_and_check(t, steps, true);
    return;
  }
  FAIL() << "no staircase with one rail and rises of at most 0.12 m in 200 seeds";
}

// Up the first ramp of at least 8 degrees: the soles tilt with it.
TEST(TerrainProblem, PlansOntoARampWithTiltedSoles) {
  for (uint64_t seed = 1; seed < 200; ++seed) {
    const TerrainCase t = make_terrain("ramp", seed, planner_terrain_ranges());
    if (t.description.find("up") == std::string::npos || std::acos(t.surfaces[1].normal.z()) < 8 * M_PI / 180) continue;
    const std::vector<FootPlacement> steps = side_by_side(t, {0.45, 0.7});
    ASSERT_FALSE(steps.empty()) << t.description;
    EXPECT_NEAR(steps.back().sole.R.col(2).dot(t.surfaces[1].normal), 1.0, 1e-9);
    plan_and_check(t, steps, false);
    return;
  }
  FAIL() << "no ramp up of 8 degrees or more in 200 seeds";
}

}  // namespace
}  // namespace mc
