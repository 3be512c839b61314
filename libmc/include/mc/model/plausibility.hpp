// Whether a robot state or a torque command is physically plausible for a model: finite, the
// base within a region around the world's origin, joints near their limits, velocities and
// torques within multiples of the URDF's limits. A state that fails is never acted on: it is a
// corrupted message, or a simulation that diverged (a base at 5e28 m once passed for a state).
#pragma once

#include <string>

#include "mc/model/data.hpp"

namespace mc {

struct PlausibilityLimits {
  double max_base_distance = 1000;  // [m] of the base from the world's origin
  double joint_limit_margin = 0.5;  // [rad] or [m] beyond a joint's limits
  // |qdot_j| <= factor * velocity limit (or default_joint_velocity). Generous on purpose: a light
  // wrist swings at 10-30x its limit while the robot settles; refusing such a state takes the
  // controller away exactly when it is needed (the demo's robot fell that way at a factor of 10)
  double velocity_factor = 100;
  double default_joint_velocity = 50;  // [rad/s] for joints without a URDF velocity limit
  double max_base_speed = 20;          // [m/s]
  double max_base_rate = 50;           // [rad/s]
  double effort_factor = 10;           // |tau_j| <= factor * effort limit (joints with one)
};

// "" when plausible; otherwise the first implausible quantity, named, with its value and bound.
// nu = (v_b, w_b, qdot); an empty nu is not checked.
std::string implausible_state(const Model& model, const Configuration& config, const Eigen::VectorXd& nu,
                              const PlausibilityLimits& limits = {});
// "" when every torque is finite and within effort_factor times its joint's effort limit.
std::string implausible_torques(const Model& model, const Eigen::VectorXd& tau, const PlausibilityLimits& limits = {});

}  // namespace mc
