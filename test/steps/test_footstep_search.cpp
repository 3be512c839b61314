// Alg. 2 over synthetic support maps: flat ground, stairs of 0.05-0.18 m rises, stepping stones,
// a ramp, a gap too wide, a goal off the map, an empty map; every plan checked by an
// independent validator (each step a candidate of the step set relative to the previous stance
// foot, the enlarged footprint inside its surface, feet alternating, the goal met).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "box_steps.hpp"
#include "mc/steps/footstep_search.hpp"
#include "mc/steps/terrain_family.hpp"
#include "winding_number.hpp"

namespace mc {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The box of test/support/box_steps.hpp in the search's tests.
StepSet box_steps() {
  return StepSet(test::box_step_candidates(), 0.025);
}

StepSurface rect(int64_t id, double x0, double x1, double y0, double y1, double z, double pitch = 0) {
  // Tilted by `pitch` about y through (x0, ., z): the far edge higher for pitch > 0.
  StepSurface s;
  s.id = id;
  const Vec3 n(-std::sin(pitch), 0, std::cos(pitch));
  auto at = [&](double x, double y) { return Vec3(x, y, z + (x - x0) * std::tan(pitch)); };
  s.polygon = {at(x0, y0), at(x1, y0), at(x1, y1), at(x0, y1)};
  s.centroid = at(0.5 * (x0 + x1), 0.5 * (y0 + y1));
  s.normal = n;
  return s;
}

Pose sole(double x, double y, double z = 0, double yaw = 0) {
  Pose p;
  p.R = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  p.p = Vec3(x, y, z);
  return p;
}

using test::winding_inside;

void validate(const FootstepPlan& plan, const std::vector<StepSurface>& surfaces, const Pose& left, const Pose& right,
              const FootstepGoal& goal, const FootstepSearchParams& p) {
  ASSERT_EQ(plan.status, FootstepStatus::kOk) << plan.message;
  ASSERT_FALSE(plan.steps.empty());
  const std::vector<StepCandidate> box = test::box_step_candidates(false);  // (dx, dy, dyaw); dz below
  Pose feet[2] = {left, right};
  Foot last = other(plan.steps[0].foot);
  for (size_t k = 0; k < plan.steps.size(); ++k) {
    const FootPlacement& f = plan.steps[k];
    const std::string where = "step " + std::to_string(k);
    EXPECT_EQ(f.foot, other(last)) << where << ": feet alternate";
    const Pose& stance = feet[static_cast<int>(other(f.foot))];
    // Relative to the stance sole, in its heading frame; mirrored for the right foot.
    const double yaw0 = yaw_of(stance), c = std::cos(yaw0), s = std::sin(yaw0);
    const Vec3 d = f.sole.p - stance.p;
    double dx = c * d.x() + s * d.y(), dy = -s * d.x() + c * d.y(),
           dyaw = std::remainder(yaw_of(f.sole) - yaw0, 2 * kPi);
    if (f.foot == Foot::kRight) dy = -dy, dyaw = -dyaw;
    bool candidate = false;
    for (const StepCandidate& b : box)
      candidate |= std::fabs(b.dx - dx) < 1e-6 && std::fabs(b.dy - dy) < 1e-6 && std::fabs(b.dyaw - dyaw) < 1e-6;
    EXPECT_TRUE(candidate) << where << ": (" << dx << ", " << dy << ", " << dyaw << ") is no step of the set";
    EXPECT_LE(std::fabs(d.z()), 0.2 + 0.0125 + 1e-9) << where;
    // The enlarged footprint on its surface, and the sole on the surface's plane, z = normal.
    const StepSurface* on = nullptr;
    for (const StepSurface& sf : surfaces)
      if (sf.id == f.surface_id) on = &sf;
    ASSERT_NE(on, nullptr) << where << ": surface " << f.surface_id;
    EXPECT_NEAR(on->normal.dot(f.sole.p - on->centroid), 0, 1e-9) << where;
    EXPECT_NEAR((f.sole.R.col(2) - on->normal).norm(), 0, 1e-9) << where;
    // Less 1 nm: a footprint at a polygon's edge (the search's grid meets it exactly) is on it,
    // and rotated maps put such a corner a rounding error either side.
    const double a = 0.5 * p.foot.length + p.foot.margin - 1e-9, b = 0.5 * p.foot.width + p.foot.margin - 1e-9;
    for (int q = 0; q < 4; ++q) {
      const Vec3 corner = f.sole * Vec3((q & 1) ? a : -a, (q & 2) ? b : -b, 0);
      EXPECT_TRUE(winding_inside(on->polygon, corner.x(), corner.y())) << where << " corner " << q;
    }
    feet[static_cast<int>(f.foot)] = f.sole;
    last = f.foot;
  }
  const Vec3 mid = 0.5 * (feet[0].p + feet[1].p);
  EXPECT_LE((mid - goal.stance.p).norm(), goal.position_tolerance);
  // No sole under another surface (inside a step).
  for (const FootPlacement& f : plan.steps)
    for (const StepSurface& sf : surfaces)
      if (sf.id != f.surface_id && winding_inside(sf.polygon, f.sole.p.x(), f.sole.p.y())) {
        EXPECT_GE(sf.normal.dot(f.sole.p - sf.centroid), -1e-6) << "a sole under surface " << sf.id;
      }
}

// TORO's sole (config/robots/toro: the contact rectangle of 0.18 m x 0.09 m), 1 cm margin.
FootstepSearchParams toro_params() {
  FootstepSearchParams p;
  p.foot.length = 0.18, p.foot.width = 0.09, p.foot.margin = 0.01;
  return p;
}

struct Case {
  std::vector<StepSurface> surfaces;
  Pose left = sole(0, 0.1), right = sole(0, -0.1);
  FootstepGoal goal;
};

FootstepPlan run(const Case& c, FootstepSearchParams p = toro_params()) {
  const FootstepSearch search(box_steps(), p);
  return search.plan(SupportIndex(c.surfaces, p.max_tilt), c.left, c.right, c.goal);
}

TEST(FootstepSearch, WalksAcrossFlatGround) {
  Case c;
  c.surfaces = {rect(1, -1, 4, -2, 2, 0)};
  c.goal.stance = sole(3, 0.5, 0, 0.3);
  const FootstepPlan plan = run(c);
  validate(plan, c.surfaces, c.left, c.right, c.goal, toro_params());
  EXPECT_LE(plan.steps.size(), 30u);
  std::printf("flat 3 m: %zu steps, %d expansions, %lld validations, %.2f ms\n", plan.steps.size(), plan.expansions,
              static_cast<long long>(plan.validations), plan.planning_time * 1e3);
}

class Stairs : public ::testing::TestWithParam<double> {};

TEST_P(Stairs, ClimbsRisesUpToTheLegsReach) {
  const double rise = GetParam();
  Case c;
  c.surfaces = {rect(1, -1, 0.25, -1, 1, 0)};
  for (int k = 0; k < 5; ++k)
    c.surfaces.push_back(rect(2 + k, 0.25 + 0.28 * k, 0.53 + 0.28 * k, -0.5, 0.5, rise * (k + 1)));
  c.surfaces.push_back(rect(10, 1.65, 2.5, -1, 1, rise * 6));
  c.goal.stance = sole(2.0, 0, rise * 6);
  const FootstepPlan plan = run(c);
  validate(plan, c.surfaces, c.left, c.right, c.goal, toro_params());
  std::printf("stairs %.2f m: %zu steps, %d expansions, %.2f ms\n", rise, plan.steps.size(), plan.expansions,
              plan.planning_time * 1e3);
}
INSTANTIATE_TEST_SUITE_P(Rises, Stairs, ::testing::Values(0.05, 0.10, 0.15, 0.18));

TEST(FootstepSearch, StepsFromStoneToStone) {
  Case c;
  c.surfaces = {rect(1, -1, 0.2, -1, 1, 0), rect(20, 2.4, 3.5, -1, 1, 0)};
  // Two rows of 0.3 m stones, 0.1 m gaps, heights varying by a few centimetres.
  for (int k = 0; k < 6; ++k)
    for (int side = 0; side < 2; ++side)
      c.surfaces.push_back(rect(2 + 2 * k + side, 0.3 + 0.37 * k, 0.6 + 0.37 * k, side ? -0.35 : 0.05,
                                side ? -0.05 : 0.35, 0.03 * ((k + side) % 3)));
  c.goal.stance = sole(3.0, 0, 0);
  const FootstepPlan plan = run(c);
  validate(plan, c.surfaces, c.left, c.right, c.goal, toro_params());
}

class Debris : public ::testing::TestWithParam<unsigned> {};

TEST_P(Debris, CrossesAFieldOfBlocksOverOrAroundThem) {
  // Ground with 14 blocks of 0.25-0.6 m, 0.03-0.15 m high, scattered over the way (seeded).
  std::mt19937 rng(GetParam());
  std::uniform_real_distribution<double> x(0.4, 3.0), y(-0.9, 0.9), side(0.25, 0.6), h(0.03, 0.15);
  Case c;
  c.surfaces = {rect(1, -1, 4.5, -1.5, 1.5, 0)};
  for (int k = 0; k < 14; ++k) {
    const double x0 = x(rng), y0 = y(rng);
    c.surfaces.push_back(rect(2 + k, x0, x0 + side(rng), y0, y0 + side(rng), h(rng)));
  }
  c.goal.stance = sole(3.8, 0, 0);
  const FootstepPlan plan = run(c);
  validate(plan, c.surfaces, c.left, c.right, c.goal, toro_params());
  std::printf("debris seed %u: %zu steps, %d expansions, %.2f ms\n", GetParam(), plan.steps.size(), plan.expansions,
              plan.planning_time * 1e3);
}
INSTANTIATE_TEST_SUITE_P(Seeds, Debris, ::testing::Values(1u, 2u, 3u, 4u, 5u));

TEST(FootstepSearch, SolesFollowARamp) {
  Case c;
  const double pitch = 0.15;
  c.surfaces = {rect(1, -1, 0.3, -1, 1, 0), rect(2, 0.3, 1.8, -0.6, 0.6, 0, pitch),
                rect(3, 1.8, 3, -1, 1, 1.5 * std::tan(pitch))};
  c.goal.stance = sole(2.4, 0, 1.5 * std::tan(pitch));
  const FootstepPlan plan = run(c);
  validate(plan, c.surfaces, c.left, c.right, c.goal, toro_params());
  int on_ramp = 0;
  for (const FootPlacement& f : plan.steps) on_ramp += f.surface_id == 2;
  EXPECT_GE(on_ramp, 2) << "the ramp is 1.5 m long";
  // Too steep for max_tilt: NO_PATH, and the index says why it left the ramp out.
  FootstepSearchParams steep = toro_params();
  steep.max_tilt = 0.1;
  EXPECT_EQ(run(c, steep).status, FootstepStatus::kNoPath);
  EXPECT_NE(SupportIndex(c.surfaces, 0.1).ignored().at(0).find("surface 2: tilted 0.15"), std::string::npos);
}

TEST(FootstepSearch, AGapTooWideIsNoPathQuickly) {
  Case c;
  c.surfaces = {rect(1, -1, 0.5, -1, 1, 0), rect(2, 1.5, 3, -1, 1, 0)};  // a 1 m gap, the legs reach 0.35 m
  c.goal.stance = sole(2.5, 0, 0);
  const FootstepPlan plan = run(c);
  EXPECT_EQ(plan.status, FootstepStatus::kNoPath) << plan.message;
  EXPECT_NE(plan.message.find("no chain of support surfaces within a step"), std::string::npos) << plan.message;
  EXPECT_LT(plan.planning_time, 0.01) << "known before searching";
}

TEST(FootstepSearch, ARiseJustBeyondTheLegsIsSearchedToTheEndAndRefused) {
  // 0.22 m: within what the pre-check allows (a step's dz range plus a grid step), beyond what
  // a step reaches (0.2 m plus half a grid step). The duplicate-stance pruning ends the search.
  Case c;
  c.surfaces = {rect(1, -0.15, 0.15, -0.17, 0.17, 0), rect(2, 0.15, 1.0, -0.5, 0.5, 0.22)};  // room for the two soles
  c.goal.stance = sole(0.7, 0, 0.22);
  const FootstepPlan plan = run(c);
  EXPECT_EQ(plan.status, FootstepStatus::kNoPath) << plan.message;
  EXPECT_NE(plan.message.find("no stance reaches the goal: every reachable stance searched"), std::string::npos)
      << plan.message;
  EXPECT_GT(plan.expansions, 10) << "searched, not refused by the pre-check";
  EXPECT_LT(plan.planning_time, 1.0) << "ended by pruning, not by the budget";
}

TEST(FootstepSearch, RefusesBadRequestsAndReportsNoMap) {
  Case c;
  c.surfaces = {rect(1, -1, 4, -2, 2, 0)};
  c.goal.stance = sole(10, 0, 0);  // off the map
  FootstepPlan plan = run(c);
  EXPECT_EQ(plan.status, FootstepStatus::kNoPath);
  EXPECT_NE(plan.message.find("the goal is 6.00 m from the nearest support surface"), std::string::npos)
      << plan.message;
  c.goal.stance.p.x() = std::nan("");
  EXPECT_EQ(run(c).status, FootstepStatus::kInvalidRequest);
  c.goal.stance = sole(2, 0);
  c.goal.position_tolerance = 0;
  EXPECT_EQ(run(c).status, FootstepStatus::kInvalidRequest);
  c.goal.position_tolerance = 0.05;
  c.goal.stance = sole(2, 0, 0.5);  // over the ground, half a metre up
  plan = run(c);
  EXPECT_EQ(plan.status, FootstepStatus::kNoPath);
  EXPECT_NE(plan.message.find("of its height 0.50 m"), std::string::npos) << plan.message;
  c.surfaces.clear();
  EXPECT_EQ(run(c).status, FootstepStatus::kNoMap);
}

TEST(FootstepSearch, AStartAtTheGoalIsAnEmptyPlanEvenOffTheMap) {
  Case c;
  c.surfaces = {rect(1, 5, 6, -1, 1, 0)};  // far from the soles
  c.goal.stance = sole(0, 0, 0);
  const FootstepPlan plan = run(c);
  EXPECT_EQ(plan.status, FootstepStatus::kOk) << plan.message;
  EXPECT_TRUE(plan.steps.empty());
}

TEST(FootstepSearch, CrossingPlanksAreLinkedThoughNoCornerIsOnTheOther) {
  // A plus: a plank along x, one along y over its middle, 2 cm higher; the goal at the far end
  // of the second one is reachable only over the first.
  Case c;
  c.surfaces = {rect(1, -0.3, 2.5, -0.3, 0.3, 0), rect(2, 1.4, 2.0, -3.0, 3.0, 0.02)};
  c.goal.stance = sole(1.7, -2.5, 0.02, -1.57);
  const SupportIndex index(c.surfaces, 0.3);
  EXPECT_EQ(index.unreachable(c.left.p, c.right.p, c.goal.stance.p, 0.35, -0.2, 0.2), "");
}

TEST(FootstepSearch, BudgetsEndTheSearch) {
  Case c;
  c.surfaces = {rect(1, -1, 30, -2, 2, 0)};
  c.goal.stance = sole(25, 0, 0);
  c.goal.max_expansions = 10;
  FootstepPlan plan = run(c);
  EXPECT_EQ(plan.status, FootstepStatus::kNoPath);
  EXPECT_NE(plan.message.find("within 10 expansions"), std::string::npos) << plan.message;
  c.goal.max_expansions = 0;
  c.goal.time_limit = 1e-6;
  plan = run(c);
  EXPECT_EQ(plan.status, FootstepStatus::kTimeout) << plan.message;
}

TEST(FootstepSearch, TheSameMapAndRequestGiveTheSamePlan) {
  Case c;
  c.surfaces = {rect(1, -1, 0.25, -1, 1, 0)};
  for (int k = 0; k < 4; ++k)
    c.surfaces.push_back(rect(2 + k, 0.25 + 0.28 * k, 0.53 + 0.28 * k, -0.5, 0.5, 0.1 * (k + 1)));
  c.goal.stance = sole(1.23, 0.1, 0.4, 0.2);  // on the fourth tread
  const FootstepPlan a = run(c), b = run(c);
  ASSERT_EQ(a.status, FootstepStatus::kOk) << a.message;
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (size_t k = 0; k < a.steps.size(); ++k) {
    EXPECT_EQ(a.steps[k].sole.p, b.steps[k].sole.p);
    EXPECT_EQ(a.steps[k].surface_id, b.steps[k].surface_id);
  }
  EXPECT_EQ(a.expansions, b.expansions);
}

// Every family, 24 seeded cases each (placed at random headings): each case has a path by
// construction, so each must be planned and pass the validator; a failure prints what was drawn.
class Family : public ::testing::TestWithParam<std::string> {};

TEST_P(Family, EveryGeneratedCaseIsPlannedAndValid) {
  int ok = 0, n = 0;
  size_t steps = 0;
  for (uint64_t seed = 1; seed <= 24; ++seed, ++n) {
    const TerrainCase t = make_terrain(GetParam(), seed);
    Case c;
    c.surfaces = t.surfaces, c.left = t.start_left, c.right = t.start_right;
    c.goal.stance = t.goal;
    const FootstepPlan plan = run(c);
    SCOPED_TRACE(GetParam() + " seed " + std::to_string(seed) + ": " + t.description);
    EXPECT_EQ(plan.status, FootstepStatus::kOk) << plan.message;
    if (plan.status != FootstepStatus::kOk) continue;
    validate(plan, c.surfaces, c.left, c.right, c.goal, toro_params());
    ++ok, steps += plan.steps.size();
  }
  std::printf("%s: %d of %d planned, %.1f steps on average\n", GetParam().c_str(), ok, n,
              ok ? static_cast<double>(steps) / ok : 0.0);
}
INSTANTIATE_TEST_SUITE_P(Terrain, Family, ::testing::ValuesIn(terrain_families()));

TEST(FootstepSearch, AMixedCourseIsTwentyStepsAndMore) {
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const TerrainCase t = make_terrain("mixed", seed);
    Case c;
    c.surfaces = t.surfaces, c.left = t.start_left, c.right = t.start_right;
    c.goal.stance = t.goal;
    const FootstepPlan plan = run(c);
    SCOPED_TRACE(t.description);
    validate(plan, c.surfaces, c.left, c.right, c.goal, toro_params());
    EXPECT_GE(plan.steps.size(), 20u);
  }
}

TEST(FootstepSearch, AStepCheckDropsTheStepsItRefuses) {
  // Stairs of 0.15 m rises: a robot that cannot step up more than 0.1 m has no path; one that
  // can is planned with the checked steps only, and the lazy check sees few of the stances.
  Case c;
  c.surfaces = {rect(1, -1, 0.25, -1, 1, 0)};
  for (int k = 0; k < 3; ++k)
    c.surfaces.push_back(rect(2 + k, 0.25 + 0.28 * k, 0.53 + 0.28 * k, -0.5, 0.5, 0.15 * (k + 1)));
  c.surfaces.push_back(rect(10, 1.09, 2.0, -1, 1, 0.6));
  c.goal.stance = sole(1.5, 0, 0.6);
  const FootstepSearch search(box_steps(), toro_params());
  const SupportIndex index(c.surfaces, 0.3);
  int64_t seen = 0;
  FootstepGoal budget = c.goal;
  budget.max_expansions = 2000;  // the ground alone holds ~10^5 stances: not searched to the end
  const FootstepPlan low = search.plan(index, c.left, c.right, budget, [&](const StepCandidate& s) {
    ++seen;
    return s.dz <= 0.1;
  });
  EXPECT_EQ(low.status, FootstepStatus::kNoPath) << low.message;
  EXPECT_EQ(low.checks, seen);
  EXPECT_GT(low.refused, 0);
  std::vector<StepCandidate> taken;
  const FootstepPlan high = search.plan(index, c.left, c.right, c.goal, [&](const StepCandidate& s) {
    taken.push_back(s);
    return s.dz <= 0.16;
  });
  ASSERT_EQ(high.status, FootstepStatus::kOk) << high.message;
  validate(high, c.surfaces, c.left, c.right, c.goal, toro_params());
  EXPECT_LT(high.checks, high.validations / 20) << "checked when expanded, not when generated";
  // Every step of the plan was checked, as the left-swing candidate it is.
  Pose feet[2] = {c.left, c.right};
  for (const FootPlacement& f : high.steps) {
    const StepCandidate s = relative_step(feet[static_cast<int>(other(f.foot))], f.sole, f.foot);
    bool checked = false;
    for (const StepCandidate& t : taken)
      checked |=
          std::fabs(t.dx - s.dx) + std::fabs(t.dy - s.dy) + std::fabs(t.dz - s.dz) + std::fabs(t.dyaw - s.dyaw) < 1e-12;
    EXPECT_TRUE(checked);
    EXPECT_GE(s.dy, 0.15 - 1e-9) << "mirrored to a left swing foot";
    EXPECT_LE(s.dz, 0.16);
    feet[static_cast<int>(f.foot)] = f.sole;
  }
}

}  // namespace
}  // namespace mc
