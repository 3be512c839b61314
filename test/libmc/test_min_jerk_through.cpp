// Minimum-jerk paths through their waypoints (issue 15 item 5): exact waypoints, rest only where
// asked, continuous velocity and acceleration, each coordinate monotone between waypoints, the
// limits and linear bounds kept, and faster than rest to rest on a dense path such as CBiRRT's.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "mc/model/spatial.hpp"
#include "mc/plan/min_jerk.hpp"

namespace mc {
namespace {

// [x_c, R_b, q (3), F]: a smooth curve sampled every few centimetres, with noise like a
// sampling planner's nodes, and one stance in the middle where the path must rest.
struct DensePath {
  PathLayout layout = PathLayout().euclidean(3).rotation().euclidean(3).euclidean(1);
  std::vector<Eigen::VectorXd> points;
  std::vector<bool> rest;
  PathLimits limits;
  DensePath() {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    const int n = 41;
    for (int k = 0; k < n; ++k) {
      const double s = static_cast<double>(k) / (n - 1);
      Eigen::VectorXd p(3 + 4 + 3 + 1);
      const Eigen::Quaterniond R(Eigen::AngleAxisd(0.6 * s, Vec3(0.3, 0.2, 1).normalized()));
      p << 0.3 * s, 0.05 * std::sin(6 * s), 0.9 + 0.02 * s, R.w(), R.x(), R.y(), R.z(), 1.2 * s + 0.01 * u(rng),
          -0.8 * std::sin(3 * s), 0.4 * s * s, 400 + 200 * std::sin(4 * s);
      points.push_back(p);
      rest.push_back(k == 0 || k == 20 || k == n - 1);
    }
    limits.max_velocity.resize(10), limits.max_acceleration.resize(10);
    limits.max_velocity << 0.1, 0.1, 0.1, 0.3, 0.3, 0.3, 0.5, 0.5, 0.5, 300;
    limits.max_acceleration << 0.5, 0.5, 0.5, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 1500;
  }
};

// Rotation limits apply per axis of the hip frame (the planner's convention).
Eigen::VectorXd in_hip_axes(const PathSample& s, const Eigen::VectorXd& x) {
  const Mat3 R = Eigen::Quaterniond(s.point[3], s.point[4], s.point[5], s.point[6]).toRotationMatrix();
  Eigen::VectorXd out = x;
  out.segment<3>(3) = R.transpose() * x.segment<3>(3);
  return out;
}

TEST(MinJerkThrough, PassesEveryWaypointRestsWhereAskedAndMovesElsewhere) {
  DensePath f;
  const MinimumJerkPath path = MinimumJerkPath::through(f.layout, f.points, f.rest, f.limits);
  const auto& t = path.waypoint_times();
  ASSERT_EQ(t.size(), f.points.size());
  int moving = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    const PathSample s = path.sample(t[k]);
    EXPECT_LT((s.point.head<3>() - f.points[k].head<3>()).norm(), 1e-12) << k;
    EXPECT_NEAR(std::fabs(s.point.segment<4>(3).dot(f.points[k].segment<4>(3))), 1.0, 1e-12) << k;
    EXPECT_LT((s.point.tail<4>() - f.points[k].tail<4>()).norm(), 1e-9) << k;
    if (f.rest[k])
      EXPECT_LT(s.velocity.norm(), 1e-12) << "waypoint " << k << " is a stance";
    else
      moving += s.velocity.head<3>().norm() > 1e-3;
  }
  EXPECT_GE(moving, static_cast<int>(f.points.size()) - 6) << "the path stops at most of its nodes";
}

// Velocity and acceleration agree on both sides of every waypoint (acceleration is zero there),
// and are the derivatives of the positions everywhere.
TEST(MinJerkThrough, VelocityAndAccelerationAreContinuousAndConsistent) {
  DensePath f;
  const MinimumJerkPath path = MinimumJerkPath::through(f.layout, f.points, f.rest, f.limits);
  const auto& t = path.waypoint_times();
  const double e = 1e-7;
  for (size_t k = 1; k + 1 < t.size(); ++k) {
    const PathSample a = path.sample(t[k] - e), b = path.sample(t[k] + e);
    // within e times the largest acceleration (the limits) and e times the jerk
    EXPECT_LT((a.velocity - b.velocity).cwiseQuotient(f.limits.max_acceleration).cwiseAbs().maxCoeff(), 4 * e) << k;
    EXPECT_LT(a.acceleration.cwiseQuotient(f.limits.max_acceleration).cwiseAbs().maxCoeff(), 1e-3) << k;
  }
  const double h = 1e-6;
  for (double s = 0.01; s < path.duration(); s += path.duration() / 53) {
    const PathSample a = path.sample(s - h), b = path.sample(s + h), m = path.sample(s);
    EXPECT_LT(((b.point.head<3>() - a.point.head<3>()) / (2 * h) - m.velocity.head<3>()).norm(), 1e-6) << s;
    EXPECT_LT(((b.point.segment<3>(7) - a.point.segment<3>(7)) / (2 * h) - m.velocity.segment<3>(6)).norm(), 1e-6);
    const Eigen::Quaterniond qa(a.point[3], a.point[4], a.point[5], a.point[6]);
    const Eigen::Quaterniond qb(b.point[3], b.point[4], b.point[5], b.point[6]);
    const Vec3 w = log_so3(qb.toRotationMatrix() * qa.toRotationMatrix().transpose()) / (2 * h);  // world
    EXPECT_LT((w - m.velocity.segment<3>(3)).norm(), 1e-6) << s;
    EXPECT_LT(((b.velocity - a.velocity) / (2 * h) - m.acceleration).head<3>().norm(), 1e-4) << s;
  }
}

// No Euclidean coordinate leaves the interval of its segment's ends: the path does not overshoot
// a quasi-static waypoint.
TEST(MinJerkThrough, EveryCoordinateIsMonotoneBetweenWaypoints) {
  DensePath f;
  const MinimumJerkPath path = MinimumJerkPath::through(f.layout, f.points, f.rest, f.limits);
  const auto& t = path.waypoint_times();
  for (size_t k = 0; k + 1 < t.size(); ++k)
    for (int i = 0; i <= 200; ++i) {
      const PathSample s = path.sample(t[k] + (t[k + 1] - t[k]) * i / 200.0);
      for (int c : {0, 1, 2, 7, 8, 9, 10}) {
        const double lo = std::min(f.points[k][c], f.points[k + 1][c]),
                     hi = std::max(f.points[k][c], f.points[k + 1][c]);
        ASSERT_GE(s.point[c], lo - 1e-12) << "segment " << k << " coordinate " << c;
        ASSERT_LE(s.point[c], hi + 1e-12) << "segment " << k << " coordinate " << c;
      }
    }
}

// The limits and a linear bound of each kind hold everywhere (the timing checks 17 samples per
// segment; between them a quartic velocity can exceed by a little: 2 %), and the limits are
// reached, not left unused.
TEST(MinJerkThrough, LimitsAndLinearBoundsHoldAndAreReached) {
  DensePath f;
  const size_t segments = f.points.size() - 1;
  f.limits.segment_bounds.resize(segments);
  Eigen::MatrixXd along_x = Eigen::MatrixXd::Zero(1, 10);
  along_x(0, 0) = 1;
  for (size_t k = 25; k < 30; ++k) {
    f.limits.segment_bounds[k].push_back(
        {PathLimits::LinearBound::Of::kVelocity, along_x, Eigen::VectorXd::Constant(1, 0.002), "x velocity"});
    f.limits.segment_bounds[k].push_back(
        {PathLimits::LinearBound::Of::kAcceleration, along_x, Eigen::VectorXd::Constant(1, 0.004), "x acceleration"});
  }
  const MinimumJerkPath path = MinimumJerkPath::through(f.layout, f.points, f.rest, f.limits);
  const auto& t = path.waypoint_times();
  double peak = 0;
  for (size_t k = 0; k < segments; ++k)
    for (int i = 0; i <= 400; ++i) {
      const PathSample s = path.sample(t[k] + (t[k + 1] - t[k]) * i / 400.0);
      const Eigen::VectorXd v = in_hip_axes(s, s.velocity).cwiseAbs().cwiseQuotient(f.limits.max_velocity);
      const Eigen::VectorXd a = in_hip_axes(s, s.acceleration).cwiseAbs().cwiseQuotient(f.limits.max_acceleration);
      ASSERT_LE(v.maxCoeff(), 1.02) << "segment " << k;
      ASSERT_LE(a.maxCoeff(), 1.02) << "segment " << k;
      peak = std::max({peak, v.maxCoeff(), std::sqrt(a.maxCoeff())});
      if (k >= 25 && k < 30) {
        ASSERT_LE(std::fabs(s.velocity[0]), 0.002 * 1.02) << "segment " << k;
        ASSERT_LE(std::fabs(s.acceleration[0]), 0.004 * 1.02) << "segment " << k;
      }
    }
  EXPECT_GT(peak, 0.95) << "no limit is reached: the path is slower than it needs to be";
  // the tight bounds set those segments' durations
  const std::vector<MinimumJerkPath::Binding> binding = path.binding_limits(f.limits);
  ASSERT_EQ(binding.size(), segments);
  for (size_t k = 25; k < 30; ++k) EXPECT_EQ(binding[k].kind, MinimumJerkPath::Binding::Kind::kBound) << k;
  EXPECT_NE(binding[5].kind, MinimumJerkPath::Binding::Kind::kBound);
}

// On a dense path a rest-to-rest segment peaks at 1.875 times its mean velocity; through the
// nodes the mean can approach the limit: more than 1.5 times faster.
TEST(MinJerkThrough, FasterThanRestToRestOnADensePath) {
  DensePath f;
  const MinimumJerkPath through = MinimumJerkPath::through(f.layout, f.points, f.rest, f.limits);
  const MinimumJerkPath stops(f.layout, f.points, f.limits.max_velocity, f.limits.max_acceleration);
  const MinimumJerkPath all_rest =
      MinimumJerkPath::through(f.layout, f.points, std::vector<bool>(f.points.size(), true), f.limits);
  EXPECT_GT(stops.duration(), 1.5 * through.duration()) << stops.duration() << " s against " << through.duration();
  EXPECT_NEAR(all_rest.duration(), stops.duration(), 0.02 * stops.duration()) << "rest everywhere is rest to rest";
  PathLimits slow = f.limits;
  slow.time_scale = 2.0;
  EXPECT_NEAR(MinimumJerkPath::through(f.layout, f.points, f.rest, slow).duration(), 2 * through.duration(), 1e-9);
}

// A plan carries times and velocities; a path made from them is the path that timed them.
TEST(MinJerkThrough, ATimedPathFromItsTimesAndVelocitiesIsTheSame) {
  DensePath f;
  const MinimumJerkPath path = MinimumJerkPath::through(f.layout, f.points, f.rest, f.limits);
  const MinimumJerkPath again(f.layout, f.points, path.waypoint_times(), path.velocities());
  PathSample into;
  for (double s = 0; s <= path.duration(); s += path.duration() / 97) {
    again.sample(s, into);
    const PathSample a = path.sample(s);
    EXPECT_LT((a.point - into.point).norm(), 1e-12);
    EXPECT_LT((a.velocity - into.velocity).norm(), 1e-12);
  }
  std::vector<double> backwards = path.waypoint_times();
  std::swap(backwards[3], backwards[4]);
  EXPECT_THROW(MinimumJerkPath(f.layout, f.points, backwards, path.velocities()), std::invalid_argument);
  EXPECT_THROW(MinimumJerkPath::through(f.layout, f.points, {true, false}, f.limits), std::invalid_argument);
}

// Velocities of another rule (a Jacobian's) are clamped into the monotone region: a descent of
// 3 mm into a rest passes no lower than its end.
TEST(MinJerkThrough, MonotoneVelocitiesKeepAGivenRateFromOvershooting) {
  const PathLayout line = PathLayout().euclidean(1);
  const std::vector<Eigen::VectorXd> z = {Eigen::VectorXd::Constant(1, 0.05), Eigen::VectorXd::Constant(1, 0.003),
                                          Eigen::VectorXd::Zero(1)};
  const std::vector<double> t = {0.0, 1.0, 1.25};
  std::vector<Eigen::VectorXd> v = {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, -0.05),
                                    Eigen::VectorXd::Zero(1)};
  const MinimumJerkPath raw(line, z, t, v);
  double lowest = 1;
  for (int i = 0; i <= 1000; ++i) lowest = std::min(lowest, raw.sample(1.0 + 0.25 * i / 1000).point[0]);
  EXPECT_LT(lowest, -1e-4) << "the fixture must overshoot unclamped";
  const MinimumJerkPath clamped(line, z, t, MinimumJerkPath::monotone_velocities(line, z, t, v));
  for (int i = 0; i <= 1000; ++i) ASSERT_GE(clamped.sample(1.0 + 0.25 * i / 1000).point[0], -1e-12);
  EXPECT_NEAR(clamped.velocities()[1][0], -2 * 0.003 / 0.25, 1e-12) << "twice the smaller slope";
}

}  // namespace
}  // namespace mc
