// Closed-loop balancing in the Bullet simulation (Sec. VI), one process, 1 kHz: standing,
// pushes at the hip, CoM shifts, a foot onto the first step, and the paper's stairs climb with
// the handrail following the planner's plan (Sec. VII), then the same on 0.15 m building stairs;
// a walk on the feet alone.
#include <gtest/gtest.h>

#include "closed_loop_fixture.hpp"
#include "mc/control/supervisor.hpp"
#include "stairs_fixture.hpp"

namespace mc {
namespace {

TEST(BalanceClosedLoop, Stands30sWithCoMErrorUnder5mm) {
  testing::ClosedLoop loop("flat");
  loop.hold_current_stance();
  double worst = 0;
  const Vec3 c0 = loop.reference.com;
  ASSERT_TRUE(loop.run(30000, [&](int i) {
    if (i % 10 == 0) worst = std::max(worst, (loop.com() - c0).norm());
  })) << "fell";
  EXPECT_LT(worst, 0.005);
}

// 40 N for 0.25 s at the hip from the front, back and sides: no fall, back within 1 cm in 2 s.
TEST(BalanceClosedLoop, PushesAtTheHipInDoubleSupport) {
  for (const Vec3& dir : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)}) {
    testing::ClosedLoop loop("flat");
    loop.hold_current_stance();
    const Vec3 c0 = loop.reference.com;
    ASSERT_TRUE(loop.run(200));
    loop.sim.push(0, 40.0 * dir, Vec3::Zero(), 0.25);
    double peak = 0;
    ASSERT_TRUE(loop.run(2250, [&](int) { peak = std::max(peak, (loop.com() - c0).norm()); }))
        << "fell after a push along " << dir.transpose();
    EXPECT_GT(peak, 0.002) << "the push did not move the robot";  // it really was pushed
    EXPECT_LT((loop.com() - c0).norm(), 0.01) << "push along " << dir.transpose();
  }
}

TEST(BalanceClosedLoop, ShiftsTheCoMOverEachFootAndBack) {
  testing::ClosedLoop loop("flat");
  loop.hold_current_stance();
  const Vec3 c0 = loop.reference.com;
  const ContactSet feet = loop.current_feet();
  for (const auto& foot : feet) {
    const Vec3 target(foot.pose.p.x(), 0.8 * foot.pose.p.y(), c0.z());  // 80% of the way over the sole
    const Vec3 from = loop.reference.com;
    ASSERT_TRUE(loop.run(3000, [&](int i) {
      const double tau = std::min(1.0, i / 2000.0), s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
      loop.reference.com = from + s * (target - from);
    }));
    EXPECT_LT((loop.com() - target).norm(), 0.005) << foot.label;
    const Vec3 back = loop.reference.com;
    ASSERT_TRUE(loop.run(3000, [&](int i) {
      const double tau = std::min(1.0, i / 2000.0), s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
      loop.reference.com = back + s * (c0 - back);
    }));
    EXPECT_LT((loop.com() - c0).norm(), 0.005);
  }
}

TEST(BalanceClosedLoop, LiftsAFootAndPlacesItOnTheFirstStep) {
  testing::ClosedLoop loop("stairs_paper");
  const ContactSet feet = loop.current_feet();
  Contact l2 = testing::sole_contact("l_sole", "L2");
  l2.pose.p = Vec3(0.36, feet[0].pose.p.y(), 0.05);
  const SequencePlan plan = loop.plan(build_contact_sequence(feet, {l2}, {}), testing::stairs_obstacles());
  ASSERT_TRUE(plan.ok) << plan.message;
  const auto r = loop.follow(plan);
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.failure, "");
  EXPECT_LT((r.final_left.p - l2.pose.p).norm(), 0.03);
  EXPECT_LT(r.max_slide, 0.01);
  EXPECT_LT(r.max_qp_residual, SupervisorConfig{}.residual_bound(BalanceGains{}));
}

TEST(BalanceClosedLoop, ClimbsThePaperStairsWithTheHandrail) {
  testing::ClosedLoop loop("stairs_paper");
  const ContactSet feet = loop.current_feet();
  std::vector<Contact> steps, hands;
  for (int i = 1; i <= 3; ++i)
    for (const bool left : {true, false}) {
      Contact c = testing::sole_contact(left ? "l_sole" : "r_sole", (left ? "L" : "R") + std::to_string(i + 1));
      c.pose.p = Vec3(0.36 + 0.22 * (i - 1), left ? 0.095 : -0.095, 0.05 * i);
      steps.push_back(c);
    }
  for (double x : {0.20, 0.64, 1.08}) hands.push_back(testing::rail_contact("H" + std::to_string(hands.size() + 1), x));
  const SequencePlan plan = loop.plan(build_contact_sequence(feet, steps, hands), testing::stairs_obstacles());
  ASSERT_TRUE(plan.ok) << plan.message;
  const auto r = loop.follow(plan);
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.failure, "");
  EXPECT_LT((r.final_left.p - steps[4].pose.p).norm(), 0.03);
  EXPECT_LT((r.final_right.p - steps[5].pose.p).norm(), 0.03);
  EXPECT_LT(r.max_slide, 0.01);  // issue #6: no contact sliding more than 1 cm (measured 6.8 mm)
  EXPECT_LT(r.max_qp_residual, SupervisorConfig{}.residual_bound(BalanceGains{}));
  std::printf("climb: %.1f s of motion, max slide %.4f m, max CoM error %.4f m\n", plan.duration, r.max_slide,
              r.max_com_error);
}

// Walking on the feet alone, four 0.2 m strides: every phase on one sole is slowed until the
// CoM's acceleration needs at most a quarter of the plan's CoP margin (single_support_cop_share),
// so the controller meets the compliance of eq. (26) on one foot: a residual under 1 N, a fifth
// of the supervisor's HOLD limit (measured 0.00 N; 4.5 N with half the margin, and 15 N on the
// first lift of 0.15 m strides from the UDP test's start without that timing, which the services
// then held).
TEST(BalanceClosedLoop, WalksOnTheFeetAloneWithinTheHoldLimitOfEq26) {
  testing::ClosedLoop loop("flat");
  const ContactSet feet = loop.current_feet();
  std::vector<Contact> steps;
  for (int i = 1; i <= 2; ++i)
    for (const ContactSet::value_type& f : feet) {
      Contact c = testing::sole_contact(f.end_effector, f.label.substr(0, 1) + std::to_string(i + 1));
      c.pose = f.pose;
      c.pose.p.x() += 0.2 * i;
      steps.push_back(c);
    }
  const SequencePlan plan = loop.plan(build_contact_sequence(feet, steps, {}), loop.obstacles());
  ASSERT_TRUE(plan.ok) << plan.message;
  const auto r = loop.follow(plan);
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.failure, "");
  EXPECT_LT(r.max_qp_residual, 0.2 * SupervisorConfig{}.residual_bound(BalanceGains{}))
      << "at plan time " << r.max_qp_residual_time;
  EXPECT_LT((r.final_left.p - steps[2].pose.p).norm(), 0.03);
  EXPECT_LT((r.final_right.p - steps[3].pose.p).norm(), 0.03);
  EXPECT_LT(r.max_slide, 0.01);
  std::printf("flat walk: %.1f s of motion, max residual %.2f N at %.1f s, max slide %.4f m, max CoM error %.4f m\n",
              plan.duration, r.max_qp_residual, r.max_qp_residual_time, r.max_slide, r.max_com_error);
}

// Building stairs: 0.15 m risers, 0.28 m treads, the rail rising along them.
TEST(BalanceClosedLoop, ClimbsTheBuildingStairsWithTheHandrail) {
  testing::ClosedLoop loop("stairs_building");
  const ContactSet feet = loop.current_feet();
  std::vector<Contact> steps, hands;
  for (int i = 1; i <= 3; ++i)
    for (const bool left : {true, false}) {
      Contact c = testing::sole_contact(left ? "l_sole" : "r_sole", (left ? "L" : "R") + std::to_string(i + 1));
      c.pose.p = Vec3(0.39 + 0.28 * (i - 1), left ? 0.095 : -0.095, 0.15 * i);
      steps.push_back(c);
    }
  for (double x : {0.20, 0.60, 1.00}) {
    Contact h = testing::rail_contact("H" + std::to_string(hands.size() + 1), x);
    h.pose.p = Vec3(x, 0.55, 0.9 + 0.15 / 0.28 * x);  // config/scenes/stairs_building.yaml
    hands.push_back(h);
  }
  const SequencePlan plan = loop.plan(build_contact_sequence(feet, steps, hands), loop.obstacles());
  ASSERT_TRUE(plan.ok) << plan.message;
  const auto r = loop.follow(plan);
  EXPECT_FALSE(r.fell);
  EXPECT_EQ(r.failure, "");
  EXPECT_LT((r.final_left.p - steps[4].pose.p).norm(), 0.03);
  EXPECT_LT((r.final_right.p - steps[5].pose.p).norm(), 0.03);
  EXPECT_LT(r.max_slide, 0.01);  // issue #6 (measured 1.3 mm)
  EXPECT_LT(r.max_qp_residual, SupervisorConfig{}.residual_bound(BalanceGains{}));
  std::printf("building climb: %.1f s of motion, max slide %.4f m, max CoM error %.4f m\n", plan.duration, r.max_slide,
              r.max_com_error);
}

}  // namespace
}  // namespace mc
