// Whole plans through the paper's stairs sequence (Sec. V-D), every waypoint checked by an
// independent validator: frames, joint limits, collisions, contact model, e_qp, torques.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <thread>

#include "mc/model/com_coordinates.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/plan/sequence_planner.hpp"
#include "model_fixtures.hpp"
#include "plan_validator.hpp"
#include "stairs_fixture.hpp"

namespace mc {
namespace {

using testing::foot_contact;
using testing::rail_contact;
using testing::toro;

ContactSequence paper_sequence(int steps) {
  const ContactSet initial = {foot_contact("l_sole", "L1", Vec3(0.03, 0.095, 0)),
                              foot_contact("r_sole", "R1", Vec3(0.03, -0.095, 0))};
  std::vector<Contact> footsteps;
  for (int i = 1; i <= 3; ++i) {
    const double x = 0.36 + 0.22 * (i - 1), z = 0.05 * i;
    footsteps.push_back(foot_contact("l_sole", "L" + std::to_string(i + 1), Vec3(x, 0.095, z)));
    footsteps.push_back(foot_contact("r_sole", "R" + std::to_string(i + 1), Vec3(x, -0.095, z)));
  }
  footsteps.resize(static_cast<size_t>(steps));
  return build_contact_sequence(initial, footsteps,
                                {rail_contact("H1", 0.20), rail_contact("H2", 0.64), rail_contact("H3", 1.08)});
}

void validate(const Model& m, CollisionChecker& checker, const SequencePlan& plan) {
  const testing::PlanCheck check = testing::check_plan(m, checker, plan);
  EXPECT_EQ(check.error, "");
  EXPECT_EQ(check.waypoints, plan.waypoints.size());
}

TEST(SequencePlanner, PaperStairsWithTheHandrail) {
  const Model& m = toro();
  CollisionChecker checker(m, testing::stairs_obstacles(), Configuration::neutral(m));
  const ContactSequence seq = paper_sequence(6);  // all three steps: [L1,R1] ... [L4,R4,H?]
  SequencePlanOptions o;
  o.stance = testing::toro_stance_options();
  const SequencePlan plan = plan_sequence(m, &checker, seq, testing::crouched_start(m), o);
  ASSERT_TRUE(plan.ok) << plan.message;
  EXPECT_GT(plan.duration, 0.0);
  validate(m, checker, plan);
  // A level that takes the degrees of freedom stability needs stalls the IK into restarts: with
  // the joint-limit margins above stability this plan took 8 restarts and 1642 iterations (now 1
  // and 235).
  int restarts = 0, iterations = 0;
  for (const auto& t : plan.transitions) restarts += t.stance_restarts, iterations += t.stance_iterations;
  EXPECT_LE(restarts, 3);
  EXPECT_LE(iterations, 800);
}

// A plan that ends on a contact attaching loads the final set itself, at the last stance and
// within the planning margins (CoP 5 x 2.5 cm inside the sole, friction_scale of the cone), rather than
// leaving the controller to spread the load over the full soles: a sole just placed took its
// share at its edge and slid.
TEST(SequencePlanner, TheFinalSetIsLoadedWithinThePlanningMargins) {
  const Model& m = toro();
  CollisionChecker checker(m, testing::stairs_obstacles(), Configuration::neutral(m));
  const ContactSequence seq = paper_sequence(1);  // [L1,R1] -> [R1] -> [L2,R1]: it ends on an attach
  SequencePlanOptions o;
  o.stance = testing::toro_stance_options();
  const SequencePlan plan = plan_sequence(m, &checker, seq, testing::crouched_start(m), o);
  ASSERT_TRUE(plan.ok) << plan.message;
  validate(m, checker, plan);
  ASSERT_GE(plan.waypoints.size(), 2u);
  const PlanWaypoint& end = plan.waypoints.back();
  const PlanWaypoint& before = plan.waypoints[plan.waypoints.size() - 2];
  EXPECT_EQ(end.contact_set, static_cast<int>(seq.size()) - 1);
  EXPECT_NE(before.contact_set, end.contact_set) << "the last stance is still held by the set before";
  EXPECT_GT(end.time, before.time) << "the load ramp takes time";
  EXPECT_LT((end.y.com - before.y.com).norm(), 1e-12) << "at the last stance";
  const ContactSet& set = seq.back();
  ASSERT_EQ(end.wrenches.size(), set.size());
  int soles = 0;
  for (size_t c = 0; c < set.size(); ++c) {
    if (set[c].type != Contact::Type::kUnilateral) continue;  // a hand on the rail: forces only
    ++soles;
    const Eigen::VectorXd& F = end.wrenches[c];
    ASSERT_GT(F[2], set[c].min_normal_force - 1e-6) << set[c].label << " carries its share";
    EXPECT_LE(std::fabs(-F[4] / F[2]), 0.1 - o.cop_margin.x() + 1e-6) << set[c].label;
    EXPECT_LE(std::fabs(F[3] / F[2]), 0.05 - o.cop_margin.y() + 1e-6) << set[c].label;
    EXPECT_LE(F.head<2>().norm(), o.friction_scale * set[c].friction * F[2] + 1e-6) << set[c].label;
  }
  EXPECT_EQ(soles, 2);
}

// The motion goes through the path's nodes (issue 15 item 5) and rests only at the stances that
// end a transition and where the holding set changes; each sole touching down approaches its
// tread at most at touchdown_speed once within touchdown_distance of it. The same path at rest
// at every node takes more than 1.3 times as long (rest to rest peaks at 1.875 times its mean
// velocity; stances, lifts and touchdowns keep some of that).
TEST(SequencePlanner, MovesThroughItsNodesAndRestsAtEveryStance) {
  const Model& m = toro();
  CollisionChecker checker(m, testing::stairs_obstacles(), Configuration::neutral(m));
  const ContactSequence seq = paper_sequence(2);
  SequencePlanOptions o;
  o.stance = testing::toro_stance_options();
  const SequencePlan plan = plan_sequence(m, &checker, seq, testing::crouched_start(m), o);
  ASSERT_TRUE(plan.ok) << plan.message;
  validate(m, checker, plan);
  const auto& w = plan.waypoints;
  int moving = 0, interior = 0;
  Data data(m);
  Mat6X J(6, m.nv());
  for (size_t i = 0; i < w.size(); ++i) {
    ASSERT_EQ(w[i].joint_velocity.size(), m.nq());
    const double speed = w[i].joint_velocity.norm() + w[i].com_velocity.norm();
    const bool stance = i == 0 || i + 1 == w.size() || w[i + 1].phase != w[i].phase ||
                        w[i + 1].contact_set != w[i].contact_set || w[i - 1].contact_set != w[i].contact_set;
    if (stance) {
      EXPECT_EQ(speed, 0.0) << "waypoint " << i << " ends a transition or changes the holding set";
      continue;
    }
    ++interior;
    moving += speed > 1e-3;
    // a sole about to touch down: its velocity along its tread's normal (J nu of the waypoint)
    const size_t phase = static_cast<size_t>(w[i].phase);
    for (const Contact& c : seq[phase + 1]) {
      if (std::any_of(seq[phase].begin(), seq[phase].end(), [&](const Contact& o2) { return o2.label == c.label; }))
        continue;
      forward_kinematics(m, data, w[i].config);
      const Vec3 off = frame_pose(m, data, m.frame(c.end_effector)).p - c.pose.p;
      const double height = c.pose.R.col(2).dot(off);
      if (c.type != Contact::Type::kUnilateral || std::fabs(height) > o.touchdown_distance ||
          (off - height * c.pose.R.col(2)).norm() > 0.5 * (c.rect_max - c.rect_min).norm())
        continue;
      com_jacobian(m, data);
      Eigen::VectorXd nu_c(m.nv());
      nu_c << w[i].com_velocity, w[i].hip_angular_velocity, w[i].joint_velocity;
      frame_jacobian(m, data, m.frame(c.end_effector), Reference::kWorldAligned, J);
      const Vec3 v = (J * hip_velocity(data, nu_c)).head<3>();
      EXPECT_LE(std::fabs(c.pose.R.col(2).dot(v)), o.touchdown_speed * 1.02) << c.label << " at waypoint " << i;
    }
  }
  EXPECT_GT(moving, interior * 9 / 10) << "the motion stops at most of its path nodes";
  double accounted = 0;  // every segment's duration is set by some limit
  for (const auto& [limit, seconds] : plan.motion_bound_by) accounted += seconds;
  EXPECT_NEAR(accounted, plan.duration, 1e-9);
  EXPECT_GT(plan.motion_bound_by.count("touchdown speed"), 0u) << "two touchdowns, none bounded";
  SequencePlanOptions stops = o;
  stops.through_nodes = false;
  const SequencePlan slow = plan_sequence(m, &checker, seq, testing::crouched_start(m), stops);
  ASSERT_TRUE(slow.ok) << slow.message;
  ASSERT_EQ(slow.waypoints.size(), w.size()) << "the same seed plans the same path";
  for (const auto& x : slow.waypoints) EXPECT_EQ(x.joint_velocity.norm(), 0.0);
  EXPECT_GT(slow.duration, 1.3 * plan.duration) << slow.duration << " s at rest at every node, " << plan.duration;
  std::printf("two steps: %.1f s through the nodes, %.1f s at rest at every node\n", plan.duration, slow.duration);
}

// Lift-then-step: the first 0.15 m step of the building stairs goes through the two via stances,
// the sole swing_clearance above the new tread, first over the old placement, then over the
// new one (IK tolerance 1e-5 m); every waypoint valid, and the plan accounts for its time.
TEST(SequencePlanner, FootGoesOverTheRiserThroughLiftThenStepStances) {
  const Model& m = toro();
  CollisionChecker checker(
      m, testing::scene_obstacles(load_scene(std::string(MC_CONFIG_DIR) + "/scenes/stairs_building.yaml")),
      Configuration::neutral(m));
  const Vec3 l1(0.03, 0.095, 0), l2(0.39, 0.095, 0.15);  // config/scenes/stairs_building.yaml
  Contact h = rail_contact("H1", 0.20);
  h.pose.p = Vec3(0.20, 0.55, 0.9 + 0.15 / 0.28 * 0.20);
  const ContactSequence seq =
      build_contact_sequence({foot_contact("l_sole", "L1", l1), foot_contact("r_sole", "R1", Vec3(0.03, -0.095, 0))},
                             {foot_contact("l_sole", "L2", l2)}, {h});
  SequencePlanOptions o;
  o.stance = testing::toro_stance_options();
  const SequencePlan plan = plan_sequence(m, &checker, seq, testing::crouched_start(m), o);
  ASSERT_TRUE(plan.ok) << plan.message;
  validate(m, checker, plan);
  Data d(m);
  bool over_old = false, over_new = false;
  const double z = l2.z() + o.swing_clearance;
  for (const auto& w : plan.waypoints) {
    forward_kinematics(m, d, w.config);
    const Vec3 p = frame_pose(m, d, m.frame("l_sole")).p;
    over_old = over_old || (p - Vec3(l1.x(), l1.y(), z)).norm() < 1e-4;
    over_new = over_new || (p - Vec3(l2.x(), l2.y(), z)).norm() < 1e-4;
  }
  EXPECT_TRUE(over_old);
  EXPECT_TRUE(over_new);
  ASSERT_EQ(plan.transitions.size(), seq.size() - 1);
  double accounted = 0;
  for (const auto& t : plan.transitions) {
    EXPECT_GE(t.attempts, 1) << t.name;
    EXPECT_GT(t.path_nodes, 1) << t.name;
    accounted += t.stance_time + t.path_time;
  }
  EXPECT_LE(accounted, plan.planning_time);
}

TEST(SequencePlanner, SameSeedSamePlan) {
  const Model& m = toro();
  CollisionChecker checker(m, testing::stairs_obstacles(), Configuration::neutral(m));
  const ContactSequence seq = paper_sequence(1);
  SequencePlanOptions o;
  o.stance = testing::toro_stance_options();
  const SequencePlan a = plan_sequence(m, &checker, seq, testing::crouched_start(m), o);
  const SequencePlan b = plan_sequence(m, &checker, seq, testing::crouched_start(m), o);
  ASSERT_TRUE(a.ok && b.ok);
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (size_t i = 0; i < a.waypoints.size(); ++i) EXPECT_EQ(a.waypoints[i].y.q, b.waypoints[i].y.q);
}

// The plan is a function of its inputs and seeds, not of the machine's speed: CBiRRT's budget is
// counted in nodes. The same plan with a time per path a thousand times too short for any path,
// and with both cores busy with other work.
TEST(SequencePlanner, NeitherTimeLimitsNorLoadChangeThePlan) {
  const Model& m = toro();
  CollisionChecker checker(m, testing::stairs_obstacles(), Configuration::neutral(m));
  const ContactSequence seq = paper_sequence(2);
  SequencePlanOptions o;
  o.stance = testing::toro_stance_options();
  const SequencePlan a = plan_sequence(m, &checker, seq, testing::crouched_start(m), o);
  ASSERT_TRUE(a.ok) << a.message;
  auto same = [&](const SequencePlan& b, const char* what) {
    ASSERT_TRUE(b.ok) << what << ": " << b.message;
    ASSERT_EQ(a.waypoints.size(), b.waypoints.size()) << what;
    for (size_t i = 0; i < a.waypoints.size(); ++i) ASSERT_EQ(a.waypoints[i].y.q, b.waypoints[i].y.q) << what << i;
  };
  SequencePlanOptions hurried = o;
  hurried.first_path_time_limit = 1e-3, hurried.path.time_limit = 1e-3;
  same(plan_sequence(m, &checker, seq, testing::crouched_start(m), hurried), "per-path time limits of 1 ms");
  std::atomic<bool> busy{true};
  std::vector<std::thread> hogs;
  for (int i = 0; i < 3; ++i)
    hogs.emplace_back([&] {
      volatile double x = 1;
      while (busy) x = x * 1.0000001 + 1e-9;
    });
  const SequencePlan loaded = plan_sequence(m, &checker, seq, testing::crouched_start(m), o);
  busy = false;
  for (auto& h : hogs) h.join();
  same(loaded, "with three busy threads on two cores");
}

// The validator is not a rubber stamp: each kind of broken waypoint is caught.
TEST(SequencePlanner, ValidatorCatchesBrokenPlans) {
  const Model& m = toro();
  CollisionChecker checker(m, testing::stairs_obstacles(), Configuration::neutral(m));
  SequencePlanOptions o;
  o.stance = testing::toro_stance_options();
  const SequencePlan plan = plan_sequence(m, &checker, paper_sequence(1), testing::crouched_start(m), o);
  ASSERT_TRUE(plan.ok) << plan.message;
  ASSERT_EQ(testing::check_plan(m, checker, plan).error, "");
  auto broken = [&](const std::function<void(PlanWaypoint&)>& edit) {
    SequencePlan p = plan;
    edit(p.waypoints[p.waypoints.size() / 2]);
    return testing::check_plan(m, checker, p).error;
  };
  EXPECT_NE(broken([](PlanWaypoint& w) { w.config.base_position.x() += 0.002; }).find("from its contact frame"),
            std::string::npos);
  EXPECT_NE(broken([&](PlanWaypoint& w) {
              w.config.q[m.joint("r_elbow")] = m.joints[m.joint("r_elbow")].upper + 0.01;
            }).find("out of its limits"),
            std::string::npos);
  EXPECT_NE(broken([](PlanWaypoint& w) { w.wrenches[0][2] += 1.0; }).find("static equilibrium"), std::string::npos);
  EXPECT_NE(broken([](PlanWaypoint& w) { w.wrenches[0][0] += 1e4; }).find("contact model"), std::string::npos);
}

TEST(SequencePlanner, InfeasibleRequestsFailWithTheTransitionAndTheReason) {
  const Model& m = toro();
  CollisionChecker checker(m, testing::stairs_obstacles(), Configuration::neutral(m));
  SequencePlanOptions o;
  o.stance = testing::toro_stance_options();
  o.stance.max_restarts = 3;
  o.retries = 1;
  o.time_limit = 20;
  // a footstep 1.5 m ahead: out of reach
  const ContactSet initial = {foot_contact("l_sole", "L1", Vec3(0.03, 0.095, 0)),
                              foot_contact("r_sole", "R1", Vec3(0.03, -0.095, 0))};
  const ContactSequence far = build_contact_sequence(initial, {foot_contact("l_sole", "L2", Vec3(1.5, 0.095, 0))}, {});
  const auto t0 = std::chrono::steady_clock::now();
  const SequencePlan a = plan_sequence(m, &checker, far, testing::crouched_start(m), o);
  EXPECT_FALSE(a.ok);
  EXPECT_NE(a.message.find("transition"), std::string::npos) << a.message;
  EXPECT_NE(a.message.find("-> [L2,R1]"), std::string::npos) << a.message;  // placing L2 is what fails
  EXPECT_TRUE(a.message.find("stance: ") != std::string::npos || a.message.find("path: ") != std::string::npos)
      << a.message;
  // a contact on empty space: the foot 0.3 m above the ground holds nothing
  const ContactSequence air =
      build_contact_sequence(initial, {foot_contact("l_sole", "L2", Vec3(0.2, 0.095, 0.3))}, {});
  const SequencePlan b = plan_sequence(m, &checker, air, testing::crouched_start(m), o);
  EXPECT_FALSE(b.ok) << "a foothold in the air was accepted";
  EXPECT_NE(b.message.find("contact L2 (l_sole at (0.200, 0.095, 0.300)) touches nothing"), std::string::npos)
      << b.message;
  // a broken sequence
  ContactSequence broken = far;
  broken.erase(broken.begin() + 1);
  const SequencePlan c = plan_sequence(m, &checker, broken, testing::crouched_start(m), o);
  EXPECT_NE(c.message.find("invalid sequence"), std::string::npos) << c.message;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 60.0);
}

// A step no stance reaches (1.2 m ahead): the planner backs up to the transition before it and
// plans it anew, `backtracks` times, and the failure names every failed try; without
// backtracking it names one.
TEST(SequencePlanner, BacksUpBeforeFailingAndNamesEveryTry) {
  const Model& m = toro();
  CollisionChecker checker(m, testing::stairs_obstacles(), Configuration::neutral(m));
  const ContactSet initial = {foot_contact("l_sole", "L1", Vec3(0.03, 0.095, 0)),
                              foot_contact("r_sole", "R1", Vec3(0.03, -0.095, 0))};
  const ContactSequence seq = build_contact_sequence(initial, {foot_contact("r_sole", "R2", Vec3(1.23, -0.4, 0))}, {});
  ASSERT_EQ(seq.size(), 3u);  // [L1,R1] -> [L1] -> [L1,R2]
  SequencePlanOptions o;
  o.stance = testing::toro_stance_options();
  o.retries = 1;
  for (const int backtracks : {0, 2}) {
    o.backtracks = backtracks;
    const SequencePlan plan = plan_sequence(m, &checker, seq, testing::crouched_start(m), o);
    ASSERT_FALSE(plan.ok);
    EXPECT_EQ(plan.backtracks, backtracks);
    // the failing transition, and before it, each one that made the planner back up
    size_t named = 0;
    for (size_t at = 0; (at = plan.message.find("transition 1 [L1] -> [L1,R2] failed", at)) != std::string::npos; ++at)
      ++named;
    EXPECT_EQ(named, static_cast<size_t>(backtracks) + 1) << plan.message;
    EXPECT_EQ(plan.message.find("backed up after") != std::string::npos, backtracks > 0) << plan.message;
    // the accepted transition before it was planned anew with other seeds each time
    ASSERT_EQ(plan.transitions.size(), 2u);
    EXPECT_EQ(plan.transitions[1].attempts, o.retries + 1);
  }
}

}  // namespace
}  // namespace mc
