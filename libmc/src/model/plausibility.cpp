#include "mc/model/plausibility.hpp"

#include <cmath>
#include <cstdio>

namespace mc {
namespace {

std::string describe(const char* what, const std::string& name, double value, double bound) {
  char buf[192];
  std::snprintf(buf, sizeof(buf), "%s%s%s %.4g beyond its bound %.4g", what, name.empty() ? "" : " of ", name.c_str(),
                value, bound);
  return buf;
}

}  // namespace

std::string implausible_state(const Model& model, const Configuration& config, const Eigen::VectorXd& nu,
                              const PlausibilityLimits& limits) {
  if (config.q.size() != model.nq())
    return "joint positions: " + std::to_string(config.q.size()) + " for " + std::to_string(model.nq()) + " joints";
  if (!config.base_position.allFinite() || !config.base_orientation.coeffs().allFinite())
    return "the base pose is not finite";
  if (config.base_position.norm() > limits.max_base_distance)
    return describe("the base's distance from the origin", "", config.base_position.norm(), limits.max_base_distance);
  if (std::fabs(config.base_orientation.norm() - 1.0) > 1e-3) return "the base orientation is not a unit quaternion";
  for (int j = 0; j < model.nq(); ++j) {
    const Joint& joint = model.joints[j];
    const double q = config.q[j];
    if (!std::isfinite(q)) return "the position of " + joint.name + " is not finite";
    if (joint.has_position_limits &&
        (q < joint.lower - limits.joint_limit_margin || q > joint.upper + limits.joint_limit_margin))
      return describe(
          "the position", joint.name, q,
          q < joint.lower ? joint.lower - limits.joint_limit_margin : joint.upper + limits.joint_limit_margin);
  }
  if (nu.size() == 0) return "";
  if (nu.size() != model.nv()) return "velocities: " + std::to_string(nu.size()) + " for " + std::to_string(model.nv());
  if (!nu.allFinite()) return "a velocity is not finite";
  if (nu.head<3>().norm() > limits.max_base_speed)
    return describe("the base speed", "", nu.head<3>().norm(), limits.max_base_speed);
  if (nu.segment<3>(3).norm() > limits.max_base_rate)
    return describe("the base angular rate", "", nu.segment<3>(3).norm(), limits.max_base_rate);
  for (int j = 0; j < model.nq(); ++j) {
    const Joint& joint = model.joints[j];
    const double bound =
        limits.velocity_factor * (joint.velocity_limit > 0 ? joint.velocity_limit : limits.default_joint_velocity);
    if (std::fabs(nu[6 + j]) > bound) return describe("the velocity", joint.name, nu[6 + j], bound);
  }
  return "";
}

std::string implausible_torques(const Model& model, const Eigen::VectorXd& tau, const PlausibilityLimits& limits) {
  if (tau.size() != model.nq()) return "torques: " + std::to_string(tau.size()) + " for " + std::to_string(model.nq());
  for (int j = 0; j < model.nq(); ++j) {
    const Joint& joint = model.joints[j];
    if (!std::isfinite(tau[j])) return "the torque of " + joint.name + " is not finite";
    if (joint.effort_limit > 0 && std::fabs(tau[j]) > limits.effort_factor * joint.effort_limit)
      return describe("the torque", joint.name, tau[j], limits.effort_factor * joint.effort_limit);
  }
  return "";
}

}  // namespace mc
