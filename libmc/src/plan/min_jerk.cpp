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
// A waypoint velocity at most this many times the slope of either neighbouring segment keeps the
// quintic monotone between its ends (numerically: it is for velocities in [0, 2] slopes, not 2.5).
constexpr double kMonotoneRate = 2.0;
constexpr int kLimitSamples = 16;       // per segment, for the limit ratios
constexpr int kStretchIterations = 20;  // local stretches before one uniform stretch
constexpr double kMinSegment = 1e-3;    // [s] a segment moving nothing still takes a little time

Eigen::Quaterniond quat(const Eigen::VectorXd& p, int at) {
  return {p[at], p[at + 1], p[at + 2], p[at + 3]};
}

// Left Jacobian of SO(3): d/dt exp(phi) = [J_l(phi) phi']x exp(phi).
Mat3 left_jacobian(const Vec3& phi) {
  const double t = phi.norm();
  const Mat3 S = skew(phi);
  if (t < 1e-6) return Mat3::Identity() + 0.5 * S;
  return Mat3::Identity() + (1 - std::cos(t)) / (t * t) * S + (t - std::sin(t)) / (t * t * t) * S * S;
}

// Inverse of the right Jacobian J_r(phi) = J_l(-phi): a body rate at exp(phi) as a rate of phi.
Mat3 right_jacobian_inverse(const Vec3& phi) {
  const double t = phi.norm();
  const Mat3 S = skew(phi);
  if (t < 1e-6) return Mat3::Identity() + 0.5 * S;
  return Mat3::Identity() + 0.5 * S + (1 / (t * t) - (1 + std::cos(t)) / (2 * t * std::sin(t))) * S * S;
}

// Per segment, the displacement in velocity coordinates (rotations: body rotation vector).
std::vector<Eigen::VectorXd> segment_deltas(const PathLayout& layout, const std::vector<Eigen::VectorXd>& points) {
  std::vector<Eigen::VectorXd> out;
  for (size_t k = 1; k < points.size(); ++k) {
    Eigen::VectorXd d(layout.velocity_size());
    int ip = 0, iv = 0;
    for (const auto& b : layout.blocks) {
      if (b.kind == PathLayout::Block::Kind::kEuclidean) {
        d.segment(iv, b.dim) = points[k].segment(ip, b.dim) - points[k - 1].segment(ip, b.dim);
        iv += b.dim;
      } else {
        const Mat3 R0 = quat(points[k - 1], ip).normalized().toRotationMatrix();
        const Mat3 R1 = quat(points[k], ip).normalized().toRotationMatrix();
        d.segment<3>(iv) = log_so3(R0.transpose() * R1);
        iv += 3;
      }
      ip += b.dim;
    }
    out.push_back(d);
  }
  return out;
}

// Fritsch-Butland: the weighted harmonic mean of two slopes of one sign, else 0, at most
// kMonotoneRate times the smaller.
double monotone_rate(double a, double b, double ha, double hb) {
  if (!(a * b > 0)) return 0;
  const double m = 3 * (ha + hb) / ((2 * hb + ha) / a + (hb + 2 * ha) / b);
  const double cap = kMonotoneRate * std::min(std::fabs(a), std::fabs(b));
  return std::clamp(m, -cap, cap);
}

std::vector<double> times_of(const std::vector<double>& durations) {
  std::vector<double> t{0.0};
  for (double T : durations) t.push_back(t.back() + T);
  return t;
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

MinimumJerkPath::MinimumJerkPath(PathLayout layout, const std::vector<Eigen::VectorXd>& points)
    : layout_(std::move(layout)), points_(points) {
  const int np = layout_.point_size();
  if (points.empty()) throw std::invalid_argument("a path needs at least one point");
  for (const auto& p : points)
    if (p.size() != np || !p.allFinite()) throw std::invalid_argument("a point has the wrong size or is not finite");
  deltas_ = segment_deltas(layout_, points_);
}

MinimumJerkPath::MinimumJerkPath(PathLayout layout, const std::vector<Eigen::VectorXd>& points,
                                 const Eigen::VectorXd& max_velocity, const Eigen::VectorXd& max_acceleration,
                                 double time_scale, const std::vector<double>& min_durations)
    : MinimumJerkPath(std::move(layout), points) {
  const int nv = layout_.velocity_size();
  if (max_velocity.size() != nv || max_acceleration.size() != nv)
    throw std::invalid_argument("limits need " + std::to_string(nv) + " entries");
  if (!(max_velocity.minCoeff() > 0) || !(max_acceleration.minCoeff() > 0) || !(time_scale > 0))
    throw std::invalid_argument("limits and time scale must be positive");
  if (!min_durations.empty() && min_durations.size() + 1 != points.size())
    throw std::invalid_argument("min_durations needs one entry per segment");
  times_.push_back(0.0);
  for (size_t k = 0; k < deltas_.size(); ++k) {
    double T = min_durations.empty() ? 0.0 : min_durations[k];
    for (int i = 0; i < nv; ++i) {
      const double a = std::fabs(deltas_[k][i]);
      T = std::max({T, kPeakVelocity * a / max_velocity[i], std::sqrt(kPeakAcceleration * a / max_acceleration[i])});
    }
    times_.push_back(times_.back() + T * time_scale);
  }
  velocities_.assign(points.size(), Eigen::VectorXd::Zero(nv));
}

MinimumJerkPath::MinimumJerkPath(PathLayout layout, const std::vector<Eigen::VectorXd>& points,
                                 const std::vector<double>& times, const std::vector<Eigen::VectorXd>& velocities)
    : MinimumJerkPath(std::move(layout), points) {
  const int nv = layout_.velocity_size();
  if (times.size() != points.size() || velocities.size() != points.size())
    throw std::invalid_argument("a timed path needs a time and a velocity per point");
  for (size_t k = 0; k < points.size(); ++k) {
    if (!std::isfinite(times[k]) || (k > 0 && times[k] < times[k - 1]))
      throw std::invalid_argument("waypoint times must be finite and not decrease");
    if (velocities[k].size() != nv || !velocities[k].allFinite())
      throw std::invalid_argument("a waypoint velocity has the wrong size or is not finite");
  }
  times_ = times;
  velocities_ = velocities;
}

std::vector<Eigen::VectorXd> MinimumJerkPath::waypoint_velocities(const PathLayout& layout,
                                                                  const std::vector<Eigen::VectorXd>& points,
                                                                  const std::vector<double>& times,
                                                                  const std::vector<bool>& rest) {
  const int nv = layout.velocity_size();
  std::vector<Eigen::VectorXd> out(points.size(), Eigen::VectorXd::Zero(nv));
  const std::vector<Eigen::VectorXd> d = segment_deltas(layout, points);
  for (size_t k = 1; k + 1 < points.size(); ++k) {
    if (k < rest.size() && rest[k]) continue;
    const double ha = times[k] - times[k - 1], hb = times[k + 1] - times[k];
    if (!(ha > 0) || !(hb > 0)) continue;
    // a rotation's previous displacement in this waypoint's body axes is itself: exp(theta) fixes theta
    for (int i = 0; i < nv; ++i) out[k][i] = monotone_rate(d[k - 1][i] / ha, d[k][i] / hb, ha, hb);
  }
  return out;
}

std::vector<Eigen::VectorXd> MinimumJerkPath::monotone_velocities(const PathLayout& layout,
                                                                  const std::vector<Eigen::VectorXd>& points,
                                                                  const std::vector<double>& times,
                                                                  std::vector<Eigen::VectorXd> velocities) {
  const std::vector<Eigen::VectorXd> d = segment_deltas(layout, points);
  for (size_t k = 0; k < points.size() && k < velocities.size(); ++k) {
    for (Eigen::Index i = 0; i < velocities[k].size(); ++i) {
      double& v = velocities[k][i];
      // the slopes of the segments before and after (a path's ends have one)
      const bool before = k > 0 && times[k] > times[k - 1], after = k + 1 < points.size() && times[k + 1] > times[k];
      const double a = before ? d[k - 1][i] / (times[k] - times[k - 1]) : 0.0;
      const double b = after ? d[k][i] / (times[k + 1] - times[k]) : 0.0;
      const double sa = before ? a : b, sb = after ? b : a;  // at an end, its one slope twice
      if (!(sa * sb > 0) || !(v * sa > 0)) {
        v = 0;
        continue;
      }
      const double cap = kMonotoneRate * std::min(std::fabs(sa), std::fabs(sb));
      v = std::clamp(v, -cap, cap);
    }
  }
  return velocities;
}

MinimumJerkPath MinimumJerkPath::through(PathLayout layout, const std::vector<Eigen::VectorXd>& points,
                                         const std::vector<bool>& rest, const PathLimits& limits) {
  MinimumJerkPath path(std::move(layout), points);
  const int nv = path.layout_.velocity_size();
  const size_t segments = path.deltas_.size();
  if (limits.max_velocity.size() != nv || limits.max_acceleration.size() != nv)
    throw std::invalid_argument("limits need " + std::to_string(nv) + " entries");
  if (!(limits.max_velocity.minCoeff() > 0) || !(limits.max_acceleration.minCoeff() > 0) || !(limits.time_scale > 0))
    throw std::invalid_argument("limits and time scale must be positive");
  if (!limits.min_durations.empty() && limits.min_durations.size() != segments)
    throw std::invalid_argument("min_durations needs one entry per segment");
  if (!limits.segment_max_acceleration.empty() && limits.segment_max_acceleration.size() != segments)
    throw std::invalid_argument("segment_max_acceleration needs one entry per segment");
  if (!limits.segment_bounds.empty() && limits.segment_bounds.size() != segments)
    throw std::invalid_argument("segment_bounds needs one entry per segment");
  for (const auto& bounds : limits.segment_bounds)
    for (const auto& b : bounds)
      if (b.rows.cols() != nv || b.rows.rows() != b.bound.size() || !(b.bound.size() == 0 || b.bound.minCoeff() > 0))
        throw std::invalid_argument("an acceleration bound needs " + std::to_string(nv) +
                                    " columns and a positive bound per row");
  if (!rest.empty() && rest.size() != points.size()) throw std::invalid_argument("rest needs one entry per point");
  // the least any limit allows: each coordinate at its limit velocity all along, or accelerating
  // to its displacement; then stretched where the waypoint velocities make a limit exceeded
  std::vector<double> T(segments, kMinSegment);
  for (size_t k = 0; k < segments; ++k) {
    if (!limits.min_durations.empty()) T[k] = std::max(T[k], limits.min_durations[k]);
    for (int i = 0; i < nv; ++i) {
      const double a = std::fabs(path.deltas_[k][i]);
      const double amax =
          limits.segment_max_acceleration.empty() ? limits.max_acceleration[i] : limits.segment_max_acceleration[k][i];
      T[k] = std::max({T[k], a / limits.max_velocity[i], std::sqrt(a / amax)});
    }
  }
  PathLimits unscaled = limits;
  unscaled.time_scale = 1.0;
  const auto retime = [&] {
    path.times_ = times_of(T);
    path.velocities_ = waypoint_velocities(path.layout_, path.points_, path.times_, rest);
  };
  for (int it = 0; it < kStretchIterations; ++it) {
    retime();
    const std::vector<double> r = path.limit_ratios(unscaled);
    bool within = true;
    for (size_t k = 0; k < segments; ++k)
      if (r[k] > 1 + 1e-9) T[k] *= r[k] * 1.01, within = false;
    if (within) break;
  }
  retime();
  // whatever is still over: one uniform stretch, exact (velocities scale by 1/l, accelerations 1/l^2)
  const std::vector<double> r = path.limit_ratios(unscaled);
  const double worst = r.empty() ? 1.0 : *std::max_element(r.begin(), r.end());
  const double scale = std::max(1.0, worst) * limits.time_scale;
  for (double& t : T) t *= scale;
  retime();
  return path;
}

double MinimumJerkPath::duration_for_acceleration(double d, double a) {
  return std::sqrt(kPeakAcceleration * std::fabs(d) / a);
}

void MinimumJerkPath::sample_segment(size_t k, double tau, bool body_rates, PathSample& out) const {
  const int nv = layout_.velocity_size();
  out.point.resize(points_[k].size());  // no allocation once sized
  out.velocity.resize(nv);
  out.acceleration.resize(nv);
  out.point = points_[k];
  out.velocity.setZero();
  out.acceleration.setZero();
  const double T = times_[k + 1] - times_[k];
  if (!(T > 0)) return;
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
  const double s = 10 * t3 - 15 * t4 + 6 * t5, s1 = 30 * t2 - 60 * t3 + 30 * t4, s2 = 60 * tau - 180 * t2 + 120 * t3;
  const double h1 = tau - 6 * t3 + 8 * t4 - 3 * t5, h1d = 1 - 18 * t2 + 32 * t3 - 15 * t4,
               h1dd = -36 * tau + 96 * t2 - 60 * t3;
  const double h4 = -4 * t3 + 7 * t4 - 3 * t5, h4d = -12 * t2 + 28 * t3 - 15 * t4, h4dd = -24 * tau + 84 * t2 - 60 * t3;
  const Eigen::VectorXd& d = deltas_[k];
  const Eigen::VectorXd& v0 = velocities_[k];
  const Eigen::VectorXd& v1 = velocities_[k + 1];
  int ip = 0, iv = 0;
  for (const auto& b : layout_.blocks) {
    if (b.kind == PathLayout::Block::Kind::kEuclidean) {
      const auto dk = d.segment(iv, b.dim), a = v0.segment(iv, b.dim), c = v1.segment(iv, b.dim);
      out.point.segment(ip, b.dim) += s * dk + T * (h1 * a + h4 * c);
      out.velocity.segment(iv, b.dim) = s1 / T * dk + h1d * a + h4d * c;
      out.acceleration.segment(iv, b.dim) = s2 / (T * T) * dk + (h1dd * a + h4dd * c) / T;
      iv += b.dim;
    } else {
      const Vec3 theta = d.segment<3>(iv), w0 = v0.segment<3>(iv);
      const Vec3 w1 = right_jacobian_inverse(theta) * v1.segment<3>(iv);  // as a rate of phi at phi = theta
      const Vec3 phi = s * theta + T * (h1 * w0 + h4 * w1);
      const Vec3 dphi = s1 / T * theta + h1d * w0 + h4d * w1;
      const Vec3 ddphi = s2 / (T * T) * theta + (h1dd * w0 + h4dd * w1) / T;
      const Mat3 R0 = quat(points_[k], ip).normalized().toRotationMatrix();
      const Eigen::Quaterniond q(R0 * exp_so3(phi));
      out.point.segment<4>(ip) << q.w(), q.x(), q.y(), q.z();
      out.velocity.segment<3>(iv) = body_rates ? dphi : Vec3(R0 * (left_jacobian(phi) * dphi));
      out.acceleration.segment<3>(iv) = body_rates ? ddphi : Vec3(R0 * ddphi);
      iv += 3;
    }
    ip += b.dim;
  }
}

PathSample MinimumJerkPath::sample(double t) const {
  PathSample out;
  sample(t, out);
  return out;
}

void MinimumJerkPath::sample(double t, PathSample& out) const {
  if (points_.size() == 1) {
    const int nv = layout_.velocity_size();
    out.point = points_.front();
    out.velocity.setZero(nv);
    out.acceleration.setZero(nv);
    return;
  }
  if (t <= times_.front()) return sample_segment(0, 0.0, false, out);
  if (t >= times_.back()) return sample_segment(points_.size() - 2, 1.0, false, out);
  const size_t k = static_cast<size_t>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
  const double T = times_[k + 1] - times_[k];
  sample_segment(k, T > 0 ? (t - times_[k]) / T : 1.0, false, out);
}

double MinimumJerkPath::segment_ratio(const PathLimits& limits, size_t k, Binding* binding) const {
  const int nv = layout_.velocity_size();
  double out = 0;
  const auto take = [&](double r, Binding::Kind kind, int index) {
    if (!(r > out)) return;
    out = r;
    if (binding) *binding = {kind, index};
  };
  const double T = times_[k + 1] - times_[k];
  if (!limits.min_durations.empty() && limits.min_durations[k] > 0)
    take(T > 0 ? limits.min_durations[k] / T : INFINITY, Binding::Kind::kMinDuration, -1);
  const Eigen::VectorXd& amax =
      limits.segment_max_acceleration.empty() ? limits.max_acceleration : limits.segment_max_acceleration[k];
  PathSample p;
  for (int j = 0; j <= kLimitSamples; ++j) {
    sample_segment(k, static_cast<double>(j) / kLimitSamples, true, p);
    for (int i = 0; i < nv; ++i) {
      take(std::fabs(p.velocity[i]) / limits.max_velocity[i], Binding::Kind::kVelocity, i);
      take(std::sqrt(std::fabs(p.acceleration[i]) / amax[i]), Binding::Kind::kAcceleration, i);
    }
    if (limits.segment_bounds.empty()) continue;
    for (size_t b = 0; b < limits.segment_bounds[k].size(); ++b) {
      const PathLimits::LinearBound& bound = limits.segment_bounds[k][b];
      for (Eigen::Index r = 0; r < bound.rows.rows(); ++r)
        take(bound.of == PathLimits::LinearBound::Of::kVelocity
                 ? std::fabs(bound.rows.row(r).dot(p.velocity)) / bound.bound[r]
                 : std::sqrt(std::fabs(bound.rows.row(r).dot(p.acceleration)) / bound.bound[r]),
             Binding::Kind::kBound, static_cast<int>(b));
    }
  }
  return out;
}

std::vector<double> MinimumJerkPath::limit_ratios(const PathLimits& limits) const {
  std::vector<double> out(deltas_.size(), 0.0);
  for (size_t k = 0; k < deltas_.size(); ++k) out[k] = segment_ratio(limits, k, nullptr);
  return out;
}

std::vector<MinimumJerkPath::Binding> MinimumJerkPath::binding_limits(const PathLimits& limits) const {
  std::vector<Binding> out(deltas_.size());
  for (size_t k = 0; k < deltas_.size(); ++k) segment_ratio(limits, k, &out[k]);
  return out;
}

}  // namespace mc
