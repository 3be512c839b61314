// Plausibility of states and torques against the model: what a corrupted message or a diverged
// simulation looks like is refused, naming the quantity; every state a robot can be in passes.
#include <gtest/gtest.h>

#include <random>

#include "mc/model/plausibility.hpp"
#include "model_fixtures.hpp"

namespace mc {
namespace {

using testing::toro;

TEST(Plausibility, StatesWithinTheLimitsPass) {
  const Model& m = toro();
  std::mt19937_64 rng(3);
  for (int i = 0; i < 200; ++i) {
    const Configuration c = testing::random_configuration(m, rng);  // base within 1 m, joints within limits
    Eigen::VectorXd nu = Eigen::VectorXd::Random(m.nv());           // 1 m/s, 1 rad/s at most
    EXPECT_EQ(implausible_state(m, c, nu), "") << i;
  }
}

TEST(Plausibility, WhatNoRobotCanDoIsNamed) {
  const Model& m = toro();
  const Configuration ok = Configuration::neutral(m);
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(m.nv());
  auto reason = [&](Configuration c, Eigen::VectorXd nu) { return implausible_state(m, c, nu); };
  Configuration far = ok;
  far.base_position.z() = 5.4e28;  // seen after a fall in Bullet
  EXPECT_NE(reason(far, rest).find("the base's distance from the origin 5.4e+28 beyond its bound 1000"),
            std::string::npos)
      << reason(far, rest);
  Configuration nan = ok;
  nan.base_position.x() = std::nan("");
  EXPECT_EQ(reason(nan, rest), "the base pose is not finite");
  Configuration knee = ok;
  const int j = m.joint("l_knee");
  knee.q[j] = m.joints[j].upper + 0.6;
  EXPECT_NE(reason(knee, rest).find("the position of l_knee"), std::string::npos) << reason(knee, rest);
  knee.q[j] = m.joints[j].upper + 0.4;  // within the margin: an encoder's overshoot
  EXPECT_EQ(reason(knee, rest), "");
  Eigen::VectorXd fast = rest;
  fast[6 + j] = 1e308;
  EXPECT_NE(reason(ok, fast).find("the velocity of l_knee"), std::string::npos) << reason(ok, fast);
  fast = rest;
  fast[0] = 30;
  EXPECT_NE(reason(ok, fast).find("the base speed 30"), std::string::npos) << reason(ok, fast);
  Configuration skewed = ok;
  skewed.base_orientation.coeffs() *= 2;
  EXPECT_EQ(reason(skewed, rest), "the base orientation is not a unit quaternion");
}

TEST(Plausibility, TorquesBeyondTenTimesTheirLimitAreNamed) {
  const Model& m = toro();
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.nq());
  EXPECT_EQ(implausible_torques(m, tau), "");
  const int j = m.joint("r_hip_pitch");
  tau[j] = 11 * m.joints[j].effort_limit;
  EXPECT_NE(implausible_torques(m, tau).find("the torque of r_hip_pitch"), std::string::npos);
  tau[j] = std::nan("");
  EXPECT_EQ(implausible_torques(m, tau), "the torque of r_hip_pitch is not finite");
}

}  // namespace
}  // namespace mc
