// Collision distances (FCL) against closed-form geometry, and the self-collision pair set.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "mc/collision/collision_checker.hpp"
#include "mc/model/kinematics.hpp"
#include "model_fixtures.hpp"

namespace mc {
namespace {

using testing::toro;

Obstacle box(const std::string& name, const Vec3& centre, const Vec3& size) {
  Obstacle o;
  o.name = name, o.type = Obstacle::Type::kBox, o.pose.p = centre, o.size = size;
  return o;
}

TEST(Collision, ZeroPostureIsCollisionFreeWithManySelfPairs) {
  const Model& m = toro();
  const Configuration zero = Configuration::neutral(m);
  CollisionChecker checker(m, {}, zero);
  EXPECT_GT(checker.num_self_pairs(), 50);
  Data d(m);
  forward_kinematics(m, d, zero);
  checker.update(d);
  EXPECT_GT(checker.closest().distance, 0.0);
}

TEST(Collision, HeadAgainstABoxMatchesTheGeometry) {
  const Model& m = toro();
  Configuration c = Configuration::neutral(m);
  Data d(m);
  forward_kinematics(m, d, c);
  // top of the head box (the highest robot shape)
  double top = -1e9;
  int head = -1;
  for (size_t i = 0; i < m.collisions.size(); ++i) {
    const auto& s = m.collisions[i];
    const Pose X = d.body[s.body] * s.placement;
    if (s.type == CollisionShape::Type::kBox && X.p.z() + s.size.z() / 2 > top)
      top = X.p.z() + s.size.z() / 2, head = static_cast<int>(i);
  }
  ASSERT_GE(head, 0);
  const Pose H = d.body[m.collisions[head].body] * m.collisions[head].placement;
  for (double gap : {0.10, 0.01, -0.02}) {
    CollisionChecker checker(m, {box("ceiling", Vec3(H.p.x(), H.p.y(), top + gap + 0.05), Vec3(2, 2, 0.1))}, c);
    checker.update(d);
    const auto pairs = checker.close_pairs(0.2);
    double best = 1e9;
    for (const auto& p : pairs)
      if (p.environment && p.shape == head) best = std::min(best, p.distance);
    EXPECT_NEAR(best, gap, 1e-6) << "gap " << gap;
  }
}

// The supports of a contact: within the sole's and the grasp's tolerances, as configured.
TEST(Collision, ContactSurfacesFollowTheConfiguredTolerances) {
  const Model& m = toro();
  CollisionChecker checker(m, {box("floor", Vec3(0, 0, -0.05), Vec3(2, 2, 0.1))}, Configuration::neutral(m));
  const Vec3 sole(0.3, 0.0, 0.012), hand(0.3, 0.0, 0.04);  // 12 mm and 40 mm above the floor
  EXPECT_TRUE(checker.contact_surfaces(sole, true).empty()) << "5 mm by default";
  EXPECT_EQ(checker.contact_surfaces(hand, false).size(), 1u) << "5 cm by default";
  checker.set_contact_tolerances(0.015, 0.03);
  EXPECT_EQ(checker.contact_surfaces(sole, true).size(), 1u);
  EXPECT_TRUE(checker.contact_surfaces(hand, false).empty());
  EXPECT_DOUBLE_EQ(checker.surface_tolerance(), 0.015);
}

// A sole stands on a box's upper face only: a toe 5 mm short of the next step's riser (within
// the 1 cm tolerance of the box) stands on the tread, not on the step ahead; on a ramp (a box
// tilted 0.3 rad) the sole stands on the tilted face.
TEST(Collision, ASoleStandsOnTopFacesNotOnARiserItIsNear) {
  const Model& m = toro();
  Obstacle ramp = box("ramp", Vec3(3, 0, 0), Vec3(1, 1, 0.2));
  ramp.pose.R = Eigen::AngleAxisd(-0.3, Vec3::UnitY()).toRotationMatrix();
  CollisionChecker checker(m,
                           {box("tread", Vec3(0.39, 0, 0.075), Vec3(0.28, 1, 0.15)),
                            box("step_2", Vec3(0.67, 0, 0.15), Vec3(0.28, 1, 0.30)), ramp},
                           Configuration::neutral(m));
  checker.set_contact_tolerances(0.01, 0.05);
  Pose sole;
  sole.p = Vec3(0.425, 0, 0.15);  // the toe (x + 0.1) 5 mm short of the riser at x = 0.53
  checker.set_sole_rectangle(Eigen::Vector2d(-0.1, -0.05), Eigen::Vector2d(0.1, 0.05));
  const auto on = checker.contact_surfaces(sole, true);
  ASSERT_EQ(on.size(), 1u);
  EXPECT_EQ(checker.obstacles()[static_cast<size_t>(on[0])].name, "tread");
  EXPECT_EQ(checker.obstacles_near(sole.p + Vec3(0.1, 0, 0), 0.01).size(), 2u) << "the riser is that near";
  // on the ramp's upper face, 0.1 m (half its thickness) along its tilted normal from its centre
  Pose up;
  up.R = ramp.pose.R;
  up.p = ramp.pose.p + ramp.pose.R * Vec3(0, 0, 0.1);
  EXPECT_EQ(checker.contact_surfaces(up, true).size(), 1u);
}

TEST(Collision, AllowedContactsAreNotReported) {
  const Model& m = toro();
  Configuration c = Configuration::neutral(m);
  Data d(m);
  forward_kinematics(m, d, c);
  c.base_position.z() = -frame_pose(m, d, m.frame("l_sole")).p.z();
  forward_kinematics(m, d, c);
  CollisionChecker checker(m, {box("ground", Vec3(0, 0, -0.05), Vec3(10, 10, 0.1))}, Configuration::neutral(m));
  checker.update(d);
  EXPECT_FALSE(checker.close_pairs(0.001).empty());  // the soles touch the ground
  const Vec3 sole = frame_pose(m, d, m.frame("l_sole")).p;
  const auto near = checker.obstacles_near(sole, 0.002);
  ASSERT_EQ(near.size(), 1u);
  checker.set_allowed({{m.frames[m.frame("l_sole")].body, near[0]}, {m.frames[m.frame("r_sole")].body, near[0]}});
  EXPECT_TRUE(checker.close_pairs(0.001).empty());
}

TEST(Collision, ArmsThroughTheTorsoAreFound) {
  const Model& m = toro();
  CollisionChecker checker(m, {}, Configuration::neutral(m));
  Configuration c = Configuration::neutral(m);
  c.q[m.joint("l_shoulder_roll")] = m.joints[m.joint("l_shoulder_roll")].lower;  // adduct into the body
  c.q[m.joint("l_elbow")] = -1.5;
  c.q[m.joint("l_shoulder_yaw")] = 1.0;
  Data d(m);
  forward_kinematics(m, d, c);
  checker.update(d);
  const CollisionDistance worst = checker.closest();
  EXPECT_LT(worst.distance, 0.02) << checker.describe(worst);
}

// close_pairs() skips a pair when a lower bound on its distance (the shape's bounding sphere
// against the obstacle) exceeds the threshold: it must never skip one FCL finds closer.
TEST(Collision, TheObstacleBoundNeverDropsAClosePair) {
  const Model& m = toro();
  Obstacle tilted = box("tilted", Vec3(0.3, -0.2, 0.4), Vec3(0.6, 0.3, 0.05));
  tilted.pose.R = Eigen::AngleAxisd(0.4, Vec3(1, 2, 0).normalized()).toRotationMatrix();
  Obstacle rail;
  rail.name = "rail", rail.type = Obstacle::Type::kCylinder, rail.size = Vec3(0.02, 0.02, 2.0);
  rail.pose.p = Vec3(0.5, 0.3, 0.9), rail.pose.R = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()).toRotationMatrix();
  Obstacle ball;
  ball.name = "ball", ball.type = Obstacle::Type::kSphere, ball.size = Vec3::Constant(0.1),
  ball.pose.p = Vec3(0, 0.3, 1.2);
  const std::vector<Obstacle> obstacles = {box("step", Vec3(0.4, 0, 0.05), Vec3(0.3, 1.0, 0.1)), tilted, rail, ball};
  CollisionChecker checker(m, obstacles, Configuration::neutral(m));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Data d(m);
  int close = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Configuration c = Configuration::neutral(m);
    for (int j = 0; j < m.nq(); ++j) c.q[j] = m.joints[j].lower + u(rng) * (m.joints[j].upper - m.joints[j].lower);
    c.base_position = Vec3(u(rng) - 0.3, u(rng) - 0.5, 0.6 + 0.6 * u(rng));
    forward_kinematics(m, d, c);
    checker.update(d);
    for (double threshold : {0.0, 0.01, 0.05}) {
      const auto pairs = checker.close_pairs(threshold);
      for (size_t s = 0; s < m.collisions.size(); ++s)
        for (size_t o = 0; o < obstacles.size(); ++o) {
          const double dist = checker.distance({0, static_cast<int>(s), static_cast<int>(o), true});
          if (dist >= threshold) continue;
          ++close;
          const bool found = std::any_of(pairs.begin(), pairs.end(), [&](const CollisionDistance& p) {
            return p.environment && p.shape == static_cast<int>(s) && p.other == static_cast<int>(o);
          });
          EXPECT_TRUE(found) << m.collisions[s].link << " - " << obstacles[o].name << " at " << dist;
        }
    }
  }
  EXPECT_GT(close, 100) << "too few close pairs to tell";
}

}  // namespace
}  // namespace mc
