// Minimum-jerk interpolation in the combined space of kinematics and contact forces
// [y, F] (Sec. VI). Each segment between waypoints k and k+1 is the minimum-jerk polynomial
// (a quintic) that meets both waypoints with given velocities v_k, v_k+1 and zero
// acceleration:
//   p(tau) = p_k + (p_k+1 - p_k) s(tau) + T (v_k h1(tau) + v_k+1 h4(tau)),  tau = (t - t_k) / T,
//   s  = 10 tau^3 - 15 tau^4 + 6 tau^5,
//   h1 = tau - 6 tau^3 + 8 tau^4 - 3 tau^5,   h4 = -4 tau^3 + 7 tau^4 - 3 tau^5,
// so velocity and acceleration are continuous through the waypoints. With every velocity zero
// it is the rest-to-rest profile s(tau) of each segment.
//
// Rest to rest (the first constructor): each segment's duration is the shortest that keeps every
// coordinate within its velocity and acceleration limits (peak |v| = 1.875 |d|/T, peak
// |a| = 5.7735 |d|/T^2 for a displacement d) and at least the segment's given minimum.
//
// Through the waypoints (through()): the path comes to rest only where asked (stances, contact
// changes); elsewhere each coordinate's velocity is the Fritsch-Butland mean of its neighbouring
// slopes, zero where the slope changes sign and at most twice the smaller slope, which keeps each
// coordinate monotone between waypoints (no overshoot past a quasi-static waypoint). Durations
// start at the least any limit allows and are stretched where a limit is exceeded until every
// segment respects its limits.
//
// A point is a vector made of blocks: Euclidean blocks (CoM position, joints, forces) and
// rotation blocks (hip orientation R_b, stored as a unit quaternion w, x, y, z). A rotation
// segment is R(t) = R_k exp(phi(t)) with phi the quintic above in the rotation vector of the
// segment (body axes); its velocity at a waypoint is the angular velocity in that waypoint's
// body axes.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace mc {

struct PathLayout {
  struct Block {
    enum class Kind { kEuclidean, kRotation };
    Kind kind = Kind::kEuclidean;
    int dim = 0;  // Euclidean: its size; rotation: 4 (stored) / 3 (velocity)
  };
  std::vector<Block> blocks;
  PathLayout& euclidean(int dim) { return blocks.push_back({Block::Kind::kEuclidean, dim}), *this; }
  PathLayout& rotation() { return blocks.push_back({Block::Kind::kRotation, 4}), *this; }
  int point_size() const;     // stored size
  int velocity_size() const;  // rotation blocks count 3
};

struct PathSample {
  Eigen::VectorXd point;         // point_size()
  Eigen::VectorXd velocity;      // velocity_size(); rotation: angular velocity in the world frame
  Eigen::VectorXd acceleration;  // velocity_size(); rotation: R_k phi'' (world axes)
};

// Limits of a timed path, per velocity coordinate (velocity_size()); a rotation block's three
// limits bound its angular velocity and acceleration about the rotating frame's own axes.
struct PathLimits {
  Eigen::VectorXd max_velocity, max_acceleration;
  double time_scale = 1.0;                                // > 1 slows down
  std::vector<double> min_durations;                      // per segment [s], or empty
  std::vector<Eigen::VectorXd> segment_max_acceleration;  // per segment, or empty: tighter limits there
  // Per segment, linear bounds on the velocity v or the acceleration a (velocity coordinates;
  // rotations in the body axes of the segment's start): |rows v| <= bound or |rows a| <= bound
  // all along it (a sole's approach to its touchdown; the centre of pressure's shift on a single
  // sole), or empty.
  struct LinearBound {
    enum class Of { kVelocity, kAcceleration };
    Of of = Of::kAcceleration;
    Eigen::MatrixXd rows;   // r x velocity_size()
    Eigen::VectorXd bound;  // r, > 0
    std::string name;       // what it bounds, for reports
  };
  std::vector<std::vector<LinearBound>> segment_bounds;
};

class MinimumJerkPath {
 public:
  // Rest at every waypoint. min_durations, when given, has one entry per segment
  // (points.size() - 1) [s].
  MinimumJerkPath(PathLayout layout, const std::vector<Eigen::VectorXd>& points, const Eigen::VectorXd& max_velocity,
                  const Eigen::VectorXd& max_acceleration, double time_scale = 1.0,
                  const std::vector<double>& min_durations = {});
  // Through the waypoints, at rest where rest[k] (the first and last always).
  static MinimumJerkPath through(PathLayout layout, const std::vector<Eigen::VectorXd>& points,
                                 const std::vector<bool>& rest, const PathLimits& limits);
  // A path already timed: waypoint times and velocities (velocity_size() each, rotations in body
  // axes), as a plan carries them.
  MinimumJerkPath(PathLayout layout, const std::vector<Eigen::VectorXd>& points, const std::vector<double>& times,
                  const std::vector<Eigen::VectorXd>& velocities);

  // The waypoint velocities through() gives `points` at `times`: Fritsch-Butland, zero where
  // rest[k] (and at both ends).
  static std::vector<Eigen::VectorXd> waypoint_velocities(const PathLayout& layout,
                                                          const std::vector<Eigen::VectorXd>& points,
                                                          const std::vector<double>& times,
                                                          const std::vector<bool>& rest);
  // `velocities` clamped per coordinate to what keeps each segment monotone: zero where the
  // neighbouring slopes differ in sign, at most twice the smaller in size (velocities of another
  // rule, such as a Jacobian's, that would overshoot a waypoint).
  static std::vector<Eigen::VectorXd> monotone_velocities(const PathLayout& layout,
                                                          const std::vector<Eigen::VectorXd>& points,
                                                          const std::vector<double>& times,
                                                          std::vector<Eigen::VectorXd> velocities);
  // The shortest duration of a rest-to-rest segment of displacement d within acceleration a.
  static double duration_for_acceleration(double d, double a);

  double duration() const { return times_.back(); }
  const std::vector<double>& waypoint_times() const { return times_; }
  const std::vector<Eigen::VectorXd>& velocities() const { return velocities_; }  // body axes for rotations
  PathSample sample(double t) const;
  // The same into `out`, allocating nothing once `out` has been sized by a first call.
  void sample(double t, PathSample& out) const;
  // Per segment, the largest ratio of |velocity| to its limit and of sqrt(|acceleration| / its
  // limit) over the segment (sampled): 1 at a limit.
  std::vector<double> limit_ratios(const PathLimits& limits) const;
  // Per segment, the limit with that largest ratio: what its duration is set by.
  struct Binding {
    enum class Kind { kVelocity, kAcceleration, kBound, kMinDuration };
    Kind kind = Kind::kMinDuration;
    int index = -1;  // the velocity coordinate, or the segment's bound (segment_bounds[k][index])
  };
  std::vector<Binding> binding_limits(const PathLimits& limits) const;

 private:
  MinimumJerkPath(PathLayout layout, const std::vector<Eigen::VectorXd>& points);
  // tau in [0, 1] of segment k; body_rates: rotation rates of phi (body axes), not world
  void sample_segment(size_t k, double tau, bool body_rates, PathSample& out) const;
  double segment_ratio(const PathLimits& limits, size_t k, Binding* binding) const;

  PathLayout layout_;
  std::vector<Eigen::VectorXd> points_;
  std::vector<Eigen::VectorXd> deltas_;      // per segment, velocity_size(): Euclidean d, rotation theta * axis (body)
  std::vector<double> times_;                // of each waypoint
  std::vector<Eigen::VectorXd> velocities_;  // of each waypoint, velocity_size()
};

}  // namespace mc
