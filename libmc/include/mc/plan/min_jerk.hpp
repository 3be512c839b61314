// Minimum-jerk interpolation in the combined space of kinematics and contact forces
// [y, F] (Sec. VI): through a list of configurations, each segment follows
//   s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5,  tau = (t - t_k) / T_k,
// which starts and ends at rest (zero velocity and acceleration), so the quasi-static
// waypoints of the planner are met exactly. Each segment's duration is the shortest that
// keeps every coordinate within its velocity and acceleration limits (peak |v| = 1.875 |d|/T,
// peak |a| = 5.7735 |d|/T^2 for a displacement d) and at least the segment's given minimum,
// times a scale factor.
//
// A point is a vector made of blocks: Euclidean blocks (CoM position, joints, forces) and
// rotation blocks (hip orientation R_b, stored as a unit quaternion w, x, y, z), which are
// interpolated along the geodesic with the same s(tau).
#pragma once

#include <Eigen/Core>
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
  Eigen::VectorXd acceleration;  // velocity_size()
};

class MinimumJerkPath {
 public:
  // limits: per velocity coordinate (velocity_size()); a rotation block's three limits bound
  // the angular velocity and acceleration about the rotating frame's own axes. time_scale > 1
  // slows down. min_durations, when given, has one entry per segment (points.size() - 1) [s].
  MinimumJerkPath(PathLayout layout, const std::vector<Eigen::VectorXd>& points, const Eigen::VectorXd& max_velocity,
                  const Eigen::VectorXd& max_acceleration, double time_scale = 1.0,
                  const std::vector<double>& min_durations = {});
  // The shortest duration of a rest-to-rest segment of displacement d within acceleration a.
  static double duration_for_acceleration(double d, double a);

  double duration() const { return times_.back(); }
  const std::vector<double>& waypoint_times() const { return times_; }
  PathSample sample(double t) const;

 private:
  PathLayout layout_;
  std::vector<Eigen::VectorXd> points_;
  std::vector<Eigen::VectorXd> deltas_;  // per segment, velocity_size(): Euclidean d, rotation theta * axis (body)
  std::vector<double> times_;            // start time of each waypoint
};

}  // namespace mc
