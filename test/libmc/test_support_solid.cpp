// The solid under a perceived surface (support_solid.hpp): the smallest rectangle around its
// boundary, its top face on the surface's plane, down to the given height.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "mc/collision/support_solid.hpp"

namespace mc {
namespace {

// A tread 0.28 x 1.0 m turned by `yaw`, its boundary sampled densely with noise along the edges.
std::vector<Vec3> tread(double yaw, double z, double noise, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, noise);
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(yaw).toRotationMatrix();
  std::vector<Vec3> out;
  for (int k = 0; k < 400; ++k) {
    const double t = k / 100.0;  // perimeter parameter 0..4
    Eigen::Vector2d p;
    if (t < 1)
      p = {-0.14 + 0.28 * t, -0.5};
    else if (t < 2)
      p = {0.14, -0.5 + (t - 1)};
    else if (t < 3)
      p = {0.14 - 0.28 * (t - 2), 0.5};
    else
      p = {-0.14, 0.5 - (t - 3)};
    p += Eigen::Vector2d(n(rng), n(rng));
    const Eigen::Vector2d q = R * p + Eigen::Vector2d(0.4, 0.1);
    out.emplace_back(q.x(), q.y(), z);
  }
  return out;
}

TEST(SupportSolid, ATurnedTreadIsItsRectangleDownToTheFloor) {
  std::mt19937 rng(3);
  for (double yaw : {0.0, 0.3, -1.2}) {
    const std::vector<Vec3> b = tread(yaw, 0.30, 0.001, rng);
    SupportSolidOptions o;
    o.bottom_z = -0.1;
    Obstacle box;
    ASSERT_EQ(support_solid(b, Vec3(0.4, 0.1, 0.30), Vec3::UnitZ(), o, box), "");
    EXPECT_EQ(box.type, Obstacle::Type::kBox);
    // sides: 0.28 and 1.0 in some order, to the noise (3 sigma of the extreme points)
    const double a = std::min(box.size.x(), box.size.y()), c = std::max(box.size.x(), box.size.y());
    EXPECT_NEAR(a, 0.28, 0.008) << yaw;
    EXPECT_NEAR(c, 1.0, 0.008) << yaw;
    EXPECT_NEAR(box.size.z(), 0.40, 1e-9);                         // 0.30 down to -0.10
    EXPECT_NEAR(box.pose.p.z() + 0.5 * box.size.z(), 0.30, 1e-9);  // the top face on the plane
    EXPECT_NEAR((box.pose.p.head<2>() - Eigen::Vector2d(0.4, 0.1)).norm(), 0, 0.004);
    // the long side runs along the tread's y axis turned by yaw
    const Vec3 long_axis = box.size.x() > box.size.y() ? box.pose.R.col(0) : box.pose.R.col(1);
    EXPECT_GT(std::fabs(long_axis.dot(Vec3(-std::sin(yaw), std::cos(yaw), 0))), std::cos(0.02)) << yaw;
    EXPECT_NEAR(box.pose.R.determinant(), 1.0, 1e-9);
  }
}

TEST(SupportSolid, ATiltedSurfaceTiltsItsBoxAndRefusesWhatCannotBeStoodOn) {
  std::mt19937 rng(5);
  std::vector<Vec3> b = tread(0.0, 0.0, 0.0, rng);
  const double tilt = 0.2;  // a ramp rising along x
  const Vec3 n(-std::sin(tilt), 0, std::cos(tilt));
  for (Vec3& p : b) p.z() = (p.x() - 0.4) * std::tan(tilt) + 0.5;
  Obstacle box;
  SupportSolidOptions o;
  ASSERT_EQ(support_solid(b, Vec3(0.4, 0.1, 0.5), n, o, box), "");
  EXPECT_GT(box.pose.R.col(2).dot(n), 1 - 1e-9) << "the box's top face is the ramp's plane";
  EXPECT_NEAR(box.size.z(), 0.5 / std::cos(tilt), 1e-9);
  EXPECT_NE(support_solid(b, Vec3(0.4, 0.1, 0.5), Vec3(std::sin(1.0), 0, std::cos(1.0)), o, box), "");
  EXPECT_NE(support_solid({Vec3(0, 0, 0), Vec3(1, 0, 0)}, Vec3::Zero(), Vec3::UnitZ(), o, box), "");
  EXPECT_NE(support_solid({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)}, Vec3::Zero(), Vec3::UnitZ(), o, box), "")
      << "points on a line have no rectangle";
}

}  // namespace
}  // namespace mc
