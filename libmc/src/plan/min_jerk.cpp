#include "mc/plan/min_jerk.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "mc/model/spatial.hpp"

namespace mc {
namespace {

constexpr double kPeakVelocity = 1.875;          // max of s'(tau)
constexpr double kPeakAcceleration = 5.7735027;  // max of |s''(tau)| = 10 / sqrt(3)

Eigen::Quaterniond quat(const Eigen::VectorXd& p, int at) {
  return {p[at], p[at + 1], p[at + 2], p[at + 3]};
}

}  // namespace

int PathLayout::point_size() const {
  int n = 0;
  for (const auto& b : blocks) n += b.dim;
  return n;
}

int PathLayout::velocity_size() const {
  int n = 0;
  for (const auto& b : blocks) n += b.kind == Block::Kind::kRotation ? 3 : b.dim;
  return n;
}

MinimumJerkPath::MinimumJerkPath(PathLayout layout, const std::vector<Eigen::VectorXd>& points,
                                 const Eigen::VectorXd& max_velocity, const Eigen::VectorXd& max_acceleration,
                                 double time_scale, const std::vector<double>& min_durations)
    : layout_(std::move(layout)), points_(points) {
  const int np = layout_.point_size(), nv = layout_.velocity_size();
  if (points.empty()) throw std::invalid_argument("a path needs at least one point");
  if (max_velocity.size() != nv || max_acceleration.size() != nv)
    throw std::invalid_argument("limits need " + std::to_string(nv) + " entries");
  if (!(max_velocity.minCoeff() > 0) || !(max_acceleration.minCoeff() > 0) || !(time_scale > 0))
    throw std::invalid_argument("limits and time scale must be positive");
  for (const auto& p : points)
    if (p.size() != np || !p.allFinite()) throw std::invalid_argument("a point has the wrong size or is not finite");
  if (!min_durations.empty() && min_durations.size() + 1 != points.size())
    throw std::invalid_argument("min_durations needs one entry per segment");
  times_.push_back(0.0);
  for (size_t k = 1; k < points.size(); ++k) {
    Eigen::VectorXd d(nv);
    int ip = 0, iv = 0;
    for (const auto& b : layout_.blocks) {
      if (b.kind == PathLayout::Block::Kind::kEuclidean) {
        d.segment(iv, b.dim) = points[k].segment(ip, b.dim) - points[k - 1].segment(ip, b.dim);
        iv += b.dim;
      } else {
        const Mat3 R0 = quat(points[k - 1], ip).normalized().toRotationMatrix();
        const Mat3 R1 = quat(points[k], ip).normalized().toRotationMatrix();
        d.segment<3>(iv) = log_so3(R0.transpose() * R1);  // body-frame rotation vector
        iv += 3;
      }
      ip += b.dim;
    }
    double T = min_durations.empty() ? 0.0 : min_durations[k - 1];
    for (int i = 0; i < nv; ++i) {
      const double a = std::fabs(d[i]);
      T = std::max({T, kPeakVelocity * a / max_velocity[i], std::sqrt(kPeakAcceleration * a / max_acceleration[i])});
    }
    deltas_.push_back(d);
    times_.push_back(times_.back() + T * time_scale);
  }
}

double MinimumJerkPath::duration_for_acceleration(double d, double a) {
  return std::sqrt(kPeakAcceleration * std::fabs(d) / a);
}

PathSample MinimumJerkPath::sample(double t) const {
  const int nv = layout_.velocity_size();
  PathSample out;
  out.velocity = Eigen::VectorXd::Zero(nv);
  out.acceleration = Eigen::VectorXd::Zero(nv);
  if (points_.size() == 1 || t <= 0) {
    out.point = points_.front();
    return out;
  }
  if (t >= times_.back()) {
    out.point = points_.back();
    return out;
  }
  const size_t k = static_cast<size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
  const double T = times_[k + 1] - times_[k];
  out.point = points_[k];
  if (T <= 0) return out;
  const double tau = (t - times_[k]) / T;
  const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
  const double ds = 30 * tau * tau * (1 - 2 * tau + tau * tau) / T;
  const double dds = 60 * tau * (1 - 3 * tau + 2 * tau * tau) / (T * T);
  const Eigen::VectorXd& d = deltas_[k];
  int ip = 0, iv = 0;
  for (const auto& b : layout_.blocks) {
    if (b.kind == PathLayout::Block::Kind::kEuclidean) {
      out.point.segment(ip, b.dim) += s * d.segment(iv, b.dim);
      out.velocity.segment(iv, b.dim) = ds * d.segment(iv, b.dim);
      out.acceleration.segment(iv, b.dim) = dds * d.segment(iv, b.dim);
      iv += b.dim;
    } else {
      const Mat3 R0 = quat(points_[k], ip).normalized().toRotationMatrix();
      const Vec3 w = d.segment<3>(iv);  // fixed axis: R(t) = R0 exp(s w)
      const Eigen::Quaterniond q(R0 * exp_so3(s * w));
      out.point.segment<4>(ip) << q.w(), q.x(), q.y(), q.z();
      out.velocity.segment<3>(iv) = R0 * (ds * w);  // world frame
      out.acceleration.segment<3>(iv) = R0 * (dds * w);
      iv += 3;
    }
    ip += b.dim;
  }
  return out;
}

}  // namespace mc
