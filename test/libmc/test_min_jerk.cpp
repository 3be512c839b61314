// Minimum-jerk paths in [y, F]: exact waypoints, rest at waypoints, limits respected and
// reached, consistent derivatives, geodesic rotations.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

#include "mc/model/spatial.hpp"
#include "mc/plan/min_jerk.hpp"

namespace mc {
namespace {

Eigen::VectorXd point(const Vec3& com, const Eigen::Quaterniond& R, double q, double f) {
  Eigen::VectorXd p(3 + 4 + 1 + 1);
  p << com, R.w(), R.x(), R.y(), R.z(), q, f;
  return p;
}

struct Fixture {
  PathLayout layout = PathLayout().euclidean(3).rotation().euclidean(1).euclidean(1);  // x_c, R_b, q, F
  std::vector<Eigen::VectorXd> points;
  Eigen::VectorXd vmax, amax;
  Fixture() {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 5; ++k)
      points.push_back(point(Vec3(u(rng), u(rng), u(rng)) * 0.2,
                             Eigen::Quaterniond(1, u(rng) * 0.3, u(rng) * 0.3, u(rng) * 0.3).normalized(), u(rng),
                             400 + 300 * u(rng)));
    vmax.resize(8), amax.resize(8);
    vmax << 0.1, 0.1, 0.1, 0.5, 0.5, 0.5, 1.0, 500;
    amax << 0.5, 0.5, 0.5, 2.0, 2.0, 2.0, 4.0, 2000;
  }
};

TEST(MinJerk, PassesThroughEveryWaypointAtRest) {
  Fixture f;
  const MinimumJerkPath path(f.layout, f.points, f.vmax, f.amax);
  const auto& times = path.waypoint_times();
  ASSERT_EQ(times.size(), f.points.size());
  for (size_t k = 0; k < times.size(); ++k) {
    const PathSample s = path.sample(times[k]);
    // quaternions equal up to sign
    const Eigen::VectorXd& p = f.points[k];
    EXPECT_LT((s.point.head<3>() - p.head<3>()).norm(), 1e-12);
    EXPECT_NEAR(std::fabs(s.point.segment<4>(3).dot(p.segment<4>(3))), 1.0, 1e-12);
    EXPECT_LT((s.point.tail<2>() - p.tail<2>()).norm(), 1e-9);
    EXPECT_LT(s.velocity.norm(), 1e-9);
    EXPECT_LT(s.acceleration.norm(), 1e-9);
  }
}

TEST(MinJerk, LimitsAreRespectedAndReachedOnEverySegment) {
  Fixture f;
  const MinimumJerkPath path(f.layout, f.points, f.vmax, f.amax);
  const auto& times = path.waypoint_times();
  for (size_t k = 0; k + 1 < times.size(); ++k) {
    double peak_ratio = 0;
    for (int i = 0; i <= 2000; ++i) {
      const double t = times[k] + (times[k + 1] - times[k]) * i / 2000.0;
      const PathSample s = path.sample(t);
      // rotation limits apply per axis of the hip frame: bring omega and alpha into it
      const Mat3 R = Eigen::Quaterniond(s.point[3], s.point[4], s.point[5], s.point[6]).toRotationMatrix();
      Eigen::VectorXd v = s.velocity, a = s.acceleration;
      v.segment<3>(3) = R.transpose() * v.segment<3>(3);
      a.segment<3>(3) = R.transpose() * a.segment<3>(3);
      const Eigen::VectorXd v_ratio = v.cwiseAbs().cwiseQuotient(f.vmax);
      const Eigen::VectorXd a_ratio = a.cwiseAbs().cwiseQuotient(f.amax);
      ASSERT_LE(v_ratio.maxCoeff(), 1.0 + 1e-9) << "t = " << t;
      ASSERT_LE(a_ratio.maxCoeff(), 1.0 + 1e-6) << "t = " << t;
      peak_ratio = std::max({peak_ratio, v_ratio.maxCoeff(), a_ratio.maxCoeff()});
    }
    // the duration is the shortest the limits allow: some coordinate reaches its limit
    EXPECT_GT(peak_ratio, 0.99) << "segment " << k << " is slower than it needs to be";
  }
}

TEST(MinJerk, DerivativesAreConsistent) {
  Fixture f;
  const MinimumJerkPath path(f.layout, f.points, f.vmax, f.amax);
  const double h = 1e-6;
  for (double t = 0.05; t < path.duration(); t += path.duration() / 37) {
    const PathSample a = path.sample(t - h), b = path.sample(t + h), m = path.sample(t);
    const Eigen::VectorXd dv = (b.velocity - a.velocity) / (2 * h);
    EXPECT_LT((dv - m.acceleration).norm(), 1e-4 * (1 + m.acceleration.norm())) << t;
    const Eigen::Vector3d dx = (b.point.head<3>() - a.point.head<3>()) / (2 * h);
    EXPECT_LT((dx - m.velocity.head<3>()).norm(), 1e-6);
    const Eigen::Quaterniond qa(a.point[3], a.point[4], a.point[5], a.point[6]);
    const Eigen::Quaterniond qb(b.point[3], b.point[4], b.point[5], b.point[6]);
    const Vec3 w = log_so3(qb.toRotationMatrix() * qa.toRotationMatrix().transpose()) / (2 * h);  // world frame
    EXPECT_LT((w - m.velocity.segment<3>(3)).norm(), 1e-6) << t;
  }
}

TEST(MinJerk, TimeScalingStretchesTheDurations) {
  Fixture f;
  const MinimumJerkPath fast(f.layout, f.points, f.vmax, f.amax, 1.0);
  const MinimumJerkPath slow(f.layout, f.points, f.vmax, f.amax, 2.0);
  EXPECT_NEAR(slow.duration(), 2.0 * fast.duration(), 1e-12);
  EXPECT_LT((slow.sample(slow.duration() * 0.3).point - fast.sample(fast.duration() * 0.3).point).norm(), 1e-9);
}

// A segment's minimum duration holds when the limits allow it faster, and
// duration_for_acceleration is the duration whose peak acceleration is the one given.
TEST(MinJerk, MinimumDurationsSlowTheirSegmentsOnly) {
  Fixture f;
  const MinimumJerkPath free(f.layout, f.points, f.vmax, f.amax);
  std::vector<double> minimum(f.points.size() - 1, 0.0);
  const auto& t = free.waypoint_times();
  minimum[1] = 3.0 * (t[2] - t[1]);
  const MinimumJerkPath slowed(f.layout, f.points, f.vmax, f.amax, 1.0, minimum);
  const auto& u = slowed.waypoint_times();
  for (size_t k = 0; k + 1 < t.size(); ++k)
    EXPECT_NEAR(u[k + 1] - u[k], k == 1 ? minimum[1] : t[k + 1] - t[k], 1e-12) << "segment " << k;

  const double d = 0.3, a = 0.2, T = MinimumJerkPath::duration_for_acceleration(d, a);
  PathLayout line = PathLayout().euclidean(1);
  const std::vector<Eigen::VectorXd> ends = {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, d)};
  const MinimumJerkPath one(line, ends, Eigen::VectorXd::Constant(1, 1e3), Eigen::VectorXd::Constant(1, 1e3), 1.0, {T});
  double peak = 0;
  for (int i = 0; i <= 4000; ++i) peak = std::max(peak, std::fabs(one.sample(T * i / 4000.0).acceleration[0]));
  EXPECT_NEAR(peak, a, 1e-4 * a);
  EXPECT_THROW(MinimumJerkPath(f.layout, f.points, f.vmax, f.amax, 1.0, {1.0}), std::invalid_argument);
}

TEST(MinJerk, BadInputIsRejected) {
  Fixture f;
  EXPECT_THROW(MinimumJerkPath(f.layout, {}, f.vmax, f.amax), std::invalid_argument);
  EXPECT_THROW(MinimumJerkPath(f.layout, f.points, f.vmax.head(3), f.amax), std::invalid_argument);
  Eigen::VectorXd zero = f.vmax;
  zero[0] = 0;
  EXPECT_THROW(MinimumJerkPath(f.layout, f.points, zero, f.amax), std::invalid_argument);
  auto bad = f.points;
  bad[1][0] = std::nan("");
  EXPECT_THROW(MinimumJerkPath(f.layout, bad, f.vmax, f.amax), std::invalid_argument);
}

}  // namespace
}  // namespace mc
