// The supervisor's safety rules in closed loop with the Bullet simulation (issue #6, "Safety"):
// a late state damps, a long outage holds the plan, a tracking error or an infeasible force
// distribution (26) holds it, and plans that do not fit the robot or start elsewhere are
// refused with the reason.
#include <gtest/gtest.h>

#include "closed_loop_fixture.hpp"
#include "mc/control/supervisor.hpp"

namespace mc {
namespace {

struct SupervisedLoop {
  testing::ClosedLoop loop;
  Supervisor supervisor;
  std::vector<std::string> changes;  // messages of mode changes, in order
  SimState seen;                     // the state of the last tick

  explicit SupervisedLoop(const std::string& scene, SupervisorConfig config = {})
      : loop(scene), supervisor(loop.model, std::move(config)) {}

  // Delivers the current state `late` seconds after the previous one (the simulation runs on
  // with the last torques meanwhile), applies the command and steps once.
  const ControlTick& tick(double late = 0.0) {
    for (int i = 1; i < static_cast<int>(std::lround(late / 0.001)); ++i) loop.sim.step();
    seen = loop.sim.state();
    const ControlTick& t = supervisor.tick(seen.time, seen.config, seen.nu);
    if (supervisor.take_change()) changes.push_back(supervisor.message());
    for (const auto& e : t.events) loop.sim.grasp(e.end_effector, e.target);
    loop.sim.set_joint_torques(t.tau);
    loop.sim.step();
    return t;
  }
  bool run(int ticks) {
    for (int i = 0; i < ticks; ++i) {
      tick();
      if (loop.fallen(loop.sim.state().config)) return false;
    }
    return true;
  }
  double plan_time() const { return supervisor.follower() ? supervisor.follower()->time() : -1.0; }
};

// The left foot onto the first step of the paper's stairs: double support, then single support.
SequencePlan first_step_plan(testing::ClosedLoop& loop) {
  const ContactSet feet = loop.current_feet();
  Contact l2 = testing::sole_contact("l_sole", "L2");
  l2.pose.p = Vec3(0.36, feet[0].pose.p.y(), 0.05);
  return loop.plan(build_contact_sequence(feet, {l2}, {}), testing::stairs_obstacles());
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::string fmt(double seconds) {  // as the supervisor prints plan times
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", seconds);
  return b;
}

TEST(Supervisor, TakesTheStanceOfTheFirstStateAndBalances) {
  SupervisedLoop s("flat");
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kIdle);
  const Vec3 c0 = s.loop.com();
  ASSERT_TRUE(s.run(3000));
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kBalancing);
  ASSERT_EQ(s.changes.size(), 1u);
  EXPECT_EQ(s.changes[0], "balancing on 2 feet");
  EXPECT_LT((s.loop.com() - c0).norm(), 0.005);
}

// A state 9 ms late: that tick commands joint damping only, -d qdot, exactly; the next state on
// time resumes balancing on the stance it had, and the robot stays where it was.
TEST(Supervisor, DampsALateStateAndBalancesAgainWhenTheStateFlows) {
  SupervisedLoop s("flat");
  ASSERT_TRUE(s.run(500));
  const Vec3 c0 = s.supervisor.controller().data().com;
  const ControlTick& t = s.tick(0.009);
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kDamping);
  EXPECT_EQ(t.output, nullptr);
  const Eigen::VectorXd damping = -5.0 * s.seen.nu.tail(s.loop.model.nq());
  EXPECT_EQ(t.tau, damping);
  ASSERT_FALSE(s.changes.empty());
  EXPECT_TRUE(contains(s.changes.back(), "state 9.0 ms after the previous one (at most 5.0): damping"))
      << s.changes.back();
  s.tick();
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kBalancing);
  EXPECT_EQ(s.changes.back(), "state flows again");
  ASSERT_TRUE(s.run(2000));
  EXPECT_LT((s.loop.com() - c0).norm(), 0.005);
}

// Beyond max_outage while following, the plan is held at the instant the state stopped: its
// contacts stay the ones balancing, plan time stands still, the robot stays up.
TEST(Supervisor, HoldsThePlanAfterAnOutage) {
  SupervisedLoop s("stairs_paper");
  ASSERT_TRUE(s.run(100));
  const SequencePlan plan = first_step_plan(s.loop);
  ASSERT_TRUE(plan.ok) << plan.message;
  ASSERT_EQ(s.supervisor.follow(plan, 7), "");
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kFollowing);
  ASSERT_TRUE(s.run(2500));
  s.tick(0.15);
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kDamping);
  EXPECT_TRUE(contains(s.changes.back(), "state 150.0 ms after the previous one (at most 5.0): damping; plan 7 held"))
      << s.changes.back();
  const double frozen = s.plan_time();
  ASSERT_TRUE(s.run(2000));
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kHold);
  EXPECT_TRUE(contains(s.changes.back(), "state flows again; plan 7 held at")) << s.changes.back();
  EXPECT_EQ(s.plan_time(), frozen);
}

// A loaded machine delays states in bursts: a plan is paused at the first late state, the robot
// balances on the plan's reference of that instant at rest, and the plan goes on plan_pause
// seconds of state time after the last late state. Here a second of load (a state 18 ms late,
// the gap the real-time demo reported at load 20 before it fell, every 50 ms) while the left foot
// unloads and lifts for the step: the robot stays up, the plan stands still through the burst, resumes, and puts the
// foot on the step.
TEST(Supervisor, PausesThePlanThroughABurstOfLateStatesAndResumesIt) {
  SupervisedLoop s("stairs_paper");
  ASSERT_TRUE(s.run(100));
  const SequencePlan plan = first_step_plan(s.loop);
  ASSERT_TRUE(plan.ok) << plan.message;
  ASSERT_EQ(s.supervisor.follow(plan, 7), "");
  // into the plan, to where the left sole unloads (the plan's first single-support phase)
  ASSERT_TRUE(s.run(static_cast<int>(0.5 * plan.duration / 0.001)));
  const double paused_at = s.plan_time();
  int late = 0;
  for (double t = 0; t < 1.0; t += 0.05) {
    s.tick(0.018), ++late;
    EXPECT_EQ(s.supervisor.mode(), ControlMode::kDamping);
    ASSERT_TRUE(s.run(32));
    EXPECT_EQ(s.supervisor.mode(), ControlMode::kFollowing) << s.supervisor.message();
    EXPECT_EQ(s.plan_time(), paused_at) << "after late state " << late;
  }
  bool paused = false, flows = false;
  for (const std::string& c : s.changes) {
    paused = paused || contains(c, "damping; plan 7 paused at " + fmt(paused_at) + " s");
    flows = flows || contains(c, "state flows again; plan 7 paused at " + fmt(paused_at) + " s until");
  }
  EXPECT_TRUE(paused && flows) << s.changes.back();
  // on time again: still paused until plan_pause after the last late state (33 ticks ago), then on
  const int pause_ticks = static_cast<int>(std::lround(SupervisorConfig{}.plan_pause / 0.001));
  ASSERT_TRUE(s.run(pause_ticks - 33 - 5));
  EXPECT_EQ(s.plan_time(), paused_at);
  ASSERT_TRUE(s.run(10));
  EXPECT_GT(s.plan_time(), paused_at);
  EXPECT_TRUE(contains(s.changes.back(), "plan 7 resumed at " + fmt(paused_at) + " s after a late state"))
      << s.changes.back();
  const int rest = static_cast<int>((s.supervisor.follower()->reference().duration() - s.plan_time() + 1.0) / 0.001);
  ASSERT_TRUE(s.run(rest)) << "fell";
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kFollowing) << s.supervisor.message();
  EXPECT_TRUE(s.supervisor.follower()->finished());
  Data d(s.loop.model);
  forward_kinematics(s.loop.model, d, s.loop.sim.state().config);
  const Vec3 left = frame_pose(s.loop.model, d, s.loop.model.frame("l_sole")).p;
  for (const Contact& c : plan.sequence.back())
    if (c.end_effector == "l_sole") {
      EXPECT_LT((left - c.pose.p).norm(), 0.03) << left.transpose();
    }
}

// Without a plan, a long outage re-takes the stance where the robot is.
TEST(Supervisor, RetakesTheStanceAfterAnOutageWithoutAPlan) {
  SupervisedLoop s("flat");
  ASSERT_TRUE(s.run(500));
  s.tick(0.2);
  EXPECT_TRUE(contains(s.changes.back(), "damping; the stance will be taken again")) << s.changes.back();
  ASSERT_TRUE(s.run(1000));
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kBalancing);
  EXPECT_EQ(s.changes.back(), "balancing on 2 feet");
}

// State time going backwards (the simulator was reset) drops the plan.
TEST(Supervisor, DropsThePlanWhenStateTimeGoesBack) {
  SupervisedLoop s("stairs_paper");
  ASSERT_TRUE(s.run(100));
  const SequencePlan plan = first_step_plan(s.loop);
  ASSERT_TRUE(plan.ok) << plan.message;
  ASSERT_EQ(s.supervisor.follow(plan, 3), "");
  ASSERT_TRUE(s.run(500));
  s.loop.sim.reset();
  ASSERT_TRUE(s.run(1000));
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kBalancing);
  EXPECT_EQ(s.supervisor.follower(), nullptr);
  EXPECT_EQ(s.changes.back(), "state time went back (a reset): balancing on 2 feet");
}

// A push far beyond what the robot can absorb (1500 N for 0.2 s at the hip, 300 N s against a
// capture-point bound of about 24 N s): it falls, and the supervisor notices before the pelvis
// is down, commands joint damping only, refuses plans, and balances again after a reset.
TEST(Supervisor, NoticesAFallDampsAndRefusesPlansUntilAReset) {
  SupervisedLoop s("flat");
  ASSERT_TRUE(s.run(500));
  s.loop.sim.push(0, Vec3(1500, 0, 0), Vec3::Zero(), 0.2);
  int ticks = 0;
  while (s.supervisor.mode() != ControlMode::kFallen && ticks < 3000) s.tick(), ++ticks;
  ASSERT_EQ(s.supervisor.mode(), ControlMode::kFallen) << s.supervisor.message();
  EXPECT_TRUE(contains(s.changes.back(), "fallen: ")) << s.changes.back();
  EXPECT_TRUE(contains(s.changes.back(), "joint damping until a reset")) << s.changes.back();
  const ControlTick& t = s.tick();
  EXPECT_EQ(t.output, nullptr);
  EXPECT_EQ(t.tau, Eigen::VectorXd(-5.0 * s.seen.nu.tail(s.loop.model.nq())));
  SequencePlan any;
  any.waypoints.resize(1);
  EXPECT_TRUE(contains(s.supervisor.follow(any, 9), "the robot has fallen")) << s.supervisor.follow(any, 9);
  s.loop.sim.reset();
  ASSERT_TRUE(s.run(1000));
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kBalancing) << s.supervisor.message();
}

// A restarted controller given the plan it was following (whole_body_ctrl asks the planner for
// its last plan): a fresh supervisor takes the stance where the robot is, then resumes the plan
// from the point the robot is at, and the step completes.
TEST(Supervisor, AFreshSupervisorResumesThePlanWhereTheRobotIs) {
  SupervisedLoop s("stairs_paper");
  ASSERT_TRUE(s.run(100));
  const SequencePlan plan = first_step_plan(s.loop);
  ASSERT_TRUE(plan.ok) << plan.message;
  ASSERT_EQ(s.supervisor.follow(plan, 3), "");
  const double total = s.supervisor.follower()->reference().duration();
  while (s.plan_time() < 0.6 * total) ASSERT_TRUE(s.run(100)) << s.supervisor.message();
  Supervisor fresh(s.loop.model, SupervisorConfig{});
  auto tick = [&] {
    const SimState st = s.loop.sim.state();
    const ControlTick& t = fresh.tick(st.time, st.config, st.nu);
    s.loop.sim.set_joint_torques(t.tau);
    s.loop.sim.step();
  };
  tick();
  ASSERT_EQ(fresh.mode(), ControlMode::kBalancing) << fresh.message();
  ASSERT_EQ(fresh.resume(plan, 3), "");
  EXPECT_TRUE(contains(fresh.message(), "resumed plan 3 at ")) << fresh.message();
  const double resumed_at = std::stod(fresh.message().substr(std::string("resumed plan 3 at ").size()));
  EXPECT_GT(resumed_at, 0.4 * plan.duration) << fresh.message();  // not from the start
  while (!fresh.follower()->finished()) {
    tick();
    ASSERT_EQ(fresh.mode(), ControlMode::kFollowing) << fresh.message();
  }
  const Pose left = [&] {
    Data d(s.loop.model);
    forward_kinematics(s.loop.model, d, s.loop.sim.state().config);
    return frame_pose(s.loop.model, d, s.loop.model.frame("l_sole"));
  }();
  EXPECT_LT((left.p - Vec3(0.36, left.p.y(), 0.05)).norm(), 0.02) << left.p.transpose();
}

// A plan whose contacts the robot is not on cannot be resumed, and says so.
TEST(Supervisor, APlanTheRobotIsNotOnIsNotResumed) {
  SupervisedLoop s("flat");
  ASSERT_TRUE(s.run(100));
  SequencePlan plan = first_step_plan(s.loop);
  ASSERT_TRUE(plan.ok) << plan.message;
  for (auto& set : plan.sequence)
    for (auto& c : set) c.pose.p.x() += 0.5;  // every contact half a metre ahead
  const std::string why = s.supervisor.resume(plan, 4);
  EXPECT_TRUE(contains(why, "plan 4 not resumed: the robot's end effectors are not on the contacts")) << why;
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kBalancing);
}

// Balancing through a push it can absorb is not a fall.
TEST(Supervisor, AnAbsorbedPushIsNotAFall) {
  SupervisedLoop s("flat");
  ASSERT_TRUE(s.run(500));
  s.loop.sim.push(0, Vec3(100, 0, 0), Vec3::Zero(), 0.1);  // 10 N s
  ASSERT_TRUE(s.run(3000));
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kBalancing) << s.supervisor.message();
}

TEST(Supervisor, RefusesPlansThatDoNotFitWithTheReason) {
  SupervisedLoop s("stairs_paper");
  const SequencePlan plan = first_step_plan(s.loop);
  ASSERT_TRUE(plan.ok) << plan.message;
  EXPECT_EQ(s.supervisor.follow(plan, 1), "plan 1 refused: not balancing yet");
  ASSERT_TRUE(s.run(100));

  SequencePlan far = plan;  // 5 cm away along x: beyond max_plan_start_error (3 cm)
  for (auto& w : far.waypoints) w.y.com.x() += 0.05;
  EXPECT_EQ(s.supervisor.follow(far, 2), "plan 2 refused: it starts 0.050 m from the current CoM (at most 0.030)");

  SequencePlan other_robot = plan;
  for (auto& w : other_robot.waypoints) w.y.q.conservativeResize(w.y.q.size() - 1);
  EXPECT_TRUE(contains(s.supervisor.follow(other_robot, 3), "plan 3 refused: waypoints with"));

  SequencePlan unknown = plan;
  unknown.sequence.back().back().end_effector = "tail";
  EXPECT_TRUE(contains(s.supervisor.follow(unknown, 4), "plan 4 refused: contact L2 on 'tail', no frame of"));

  SequencePlan empty = plan;
  empty.waypoints.clear();
  EXPECT_EQ(s.supervisor.follow(empty, 5), "plan 5 refused: no waypoints");

  EXPECT_EQ(s.supervisor.mode(), ControlMode::kBalancing) << "a refused plan changed the mode";
  EXPECT_EQ(s.supervisor.follower(), nullptr);
  EXPECT_EQ(s.supervisor.follow(plan, 6), "");
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kFollowing);
}

// A push the CoM compliance cannot absorb within max_com_error: plan time freezes at once, the
// robot recovers on the contacts of that instant, and a new plan may take over.
TEST(Supervisor, HoldsWhenTheCoMErrorExceedsItsBound) {
  SupervisorConfig config;
  config.max_com_error = 0.01;
  SupervisedLoop s("stairs_paper", config);
  ASSERT_TRUE(s.run(100));
  const SequencePlan plan = first_step_plan(s.loop);
  ASSERT_TRUE(plan.ok) << plan.message;
  ASSERT_EQ(s.supervisor.follow(plan, 1), "");
  ASSERT_TRUE(s.run(500));
  ASSERT_EQ(s.supervisor.mode(), ControlMode::kFollowing);
  s.loop.sim.push(0, Vec3(0, 120, 0), Vec3::Zero(), 0.25);
  ASSERT_TRUE(s.run(3000)) << "fell";
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kHold);
  EXPECT_TRUE(contains(s.changes.back(), "plan 1 held at")) << s.changes.back();
  EXPECT_TRUE(contains(s.changes.back(), "CoM error 0.01")) << s.changes.back();
  const double frozen = s.plan_time();
  ASSERT_TRUE(s.run(500));
  EXPECT_EQ(s.plan_time(), frozen);
  const BalanceOutput* out = s.tick().output;
  ASSERT_NE(out, nullptr);
  EXPECT_LT(out->com_error.norm(), 0.01) << "did not recover in 3.5 s";
  EXPECT_EQ(s.supervisor.follow(first_step_plan(s.loop), 2), "");
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kFollowing);
}

// Pushes in single support that the one sole cannot resist within its CoP rectangle and
// friction cone: eq. (26) leaves a residual (the plan alone leaves none, 1e-12 N).
struct ResidualRun {
  bool pushed = false;
  double worst_before = 0, worst_after = 0;  // [N] residual before and after the push began
  int ticks_beyond = 0;                      // ticks with a residual beyond max_qp_residual
};

// Follows the first-step plan, pushes for `duration` once in single support, and runs until
// the plan is held, is done, or `ticks` after the push.
ResidualRun push_in_single_support(SupervisedLoop& s, double force, double duration, int ticks) {
  ResidualRun r;
  EXPECT_TRUE(s.run(100)) << "fell standing";
  const SequencePlan plan = first_step_plan(s.loop);
  EXPECT_TRUE(plan.ok) << plan.message;
  EXPECT_EQ(s.supervisor.follow(plan, 1), "");
  for (int i = 0; i < 30000 && s.supervisor.mode() == ControlMode::kFollowing && (!r.pushed || ticks-- > 0); ++i) {
    const ControlTick& t = s.tick();
    double& worst = r.pushed ? r.worst_after : r.worst_before;
    worst = std::max(worst, t.output->qp_residual);
    if (r.pushed && t.output->qp_residual > SupervisorConfig{}.residual_bound(BalanceGains{})) ++r.ticks_beyond;
    if (!r.pushed && t.reference->balancing.size() == 1) {
      s.loop.sim.push(0, Vec3(0, force, 0), Vec3::Zero(), duration);
      r.pushed = true;
    }
  }
  return r;
}

// The CoM and interaction bounds opened, so that only the QP rule acts.
SupervisorConfig only_the_qp_rule() {
  SupervisorConfig c;
  c.max_com_error = 1.0, c.max_interaction_error = 1.0;
  return c;
}

bool changed_to(const SupervisedLoop& s, const std::string& part) {
  for (const auto& c : s.changes)
    if (contains(c, part)) return true;
  return false;
}

// A 52 N push for 0.13 s leaves a residual beyond the bound (7.5 N) for tenths of a second: the
// plan pauses, the robot settles on the reference of that instant, and the plan goes on to its
// end (holding at the residual's first tick, as the supervisor did, stopped it). The single-
// support stance of the plan is the robustness pass's, its CoM over the sole's middle: 45 N
// leaves no residual beyond the bound (30 N did on the margin's stance), 60 N one the pause
// cannot wait out.
TEST(Supervisor, PausesThePlanThroughAResidualAndResumesIt) {
  SupervisedLoop s("stairs_paper", only_the_qp_rule());
  const ResidualRun r = push_in_single_support(s, 52, 0.13, 30000);
  ASSERT_TRUE(r.pushed) << "the plan has no single support";
  EXPECT_LT(r.worst_before, 1e-6);
  EXPECT_GT(r.ticks_beyond, 100) << "the push must leave a residual beyond the bound";
  EXPECT_TRUE(changed_to(s, "paused at")) << s.changes.back();
  EXPECT_TRUE(changed_to(s, "force distribution (26) cannot produce the compliance wrench: residual "));
  EXPECT_TRUE(changed_to(s, "once the residual of (26) was back within its bound"));
  EXPECT_EQ(s.supervisor.mode(), ControlMode::kFollowing) << s.supervisor.message();
  EXPECT_TRUE(s.supervisor.follower()->finished()) << "the plan did not go on to its end";
  EXPECT_TRUE(s.run(1000)) << "fell";
}

// A push that lasts (30 N for 3 s) leaves the residual beyond its bound while the plan is
// paused: after max_residual_pause the plan is held, and the robot stands.
TEST(Supervisor, HoldsWhenTheForceDistributionCannotMeetTheCompliance) {
  SupervisedLoop s("stairs_paper", only_the_qp_rule());
  const ResidualRun r = push_in_single_support(s, 30, 3.0, 30000);
  ASSERT_TRUE(r.pushed) << "the plan has no single support";
  ASSERT_EQ(s.supervisor.mode(), ControlMode::kHold) << s.supervisor.message();
  EXPECT_TRUE(contains(s.changes.back(), "force distribution (26) cannot produce the compliance wrench: residual "))
      << s.changes.back();
  EXPECT_TRUE(contains(s.changes.back(), " s (at most 1.00)")) << s.changes.back();
  EXPECT_GE(r.ticks_beyond, 1000);
  EXPECT_TRUE(s.run(3000)) << "fell while holding; " << s.changes.back();
}

}  // namespace
}  // namespace mc
