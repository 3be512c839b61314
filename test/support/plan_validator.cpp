#include "plan_validator.hpp"

#include <algorithm>
#include <cmath>

#include "mc/model/kinematics.hpp"

namespace mc::testing {

namespace {

bool in_set(const ContactSet& set, const Contact& k) {
  return std::any_of(set.begin(), set.end(), [&](const Contact& x) { return x.label == k.label; });
}

}  // namespace

PlanCheck check_plan(const Model& m, CollisionChecker& checker, const SequencePlan& plan) {
  PlanCheck out;
  Data d(m);
  Mat6X J(6, m.nv());
  auto fail = [&](size_t i, const std::string& what) {
    out.error = "waypoint " + std::to_string(i) + ": " + what;
    return out;
  };
  for (size_t i = 0; i < plan.waypoints.size(); ++i, ++out.waypoints) {
    const PlanWaypoint& w = plan.waypoints[i];
    if (w.contact_set < 0 || static_cast<size_t>(w.contact_set) >= plan.sequence.size())
      return fail(i, "contact set out of range");
    const ContactSet& set = plan.sequence[static_cast<size_t>(w.contact_set)];
    if (w.wrenches.size() != set.size()) return fail(i, "wrench count differs from the set's contacts");
    if (i > 0 && w.time < plan.waypoints[i - 1].time) return fail(i, "time goes backwards");
    forward_kinematics(m, d, w.config);
    com_jacobian(m, d);
    gravity_vector(m, d);
    Eigen::VectorXd generalized = Eigen::VectorXd::Zero(m.nv());  // sum J_i' F_i
    for (size_t c = 0; c < set.size(); ++c) {
      const Contact& k = set[c];
      const Pose X = frame_pose(m, d, m.frame(k.end_effector));
      const double dp = (X.p - k.pose.p).norm();
      out.max_frame_error = std::max(out.max_frame_error, dp);
      if (dp > 1e-3) return fail(i, k.label + " is " + std::to_string(dp) + " m from its contact frame");
      if (k.type == Contact::Type::kUnilateral && log_so3(X.R.transpose() * k.pose.R).norm() > 0.01)
        return fail(i, k.label + " is turned more than 0.01 rad from its contact frame");
      const double v = contact_violation(k, w.wrenches[c]);
      if (v > 1e-6) return fail(i, k.label + " violates its contact model by " + std::to_string(v));
      frame_jacobian(m, d, m.frame(k.end_effector), Reference::kLocal, J);
      generalized += J.topRows(k.dim()).transpose() * w.wrenches[c];
    }
    for (int j = 0; j < m.nq(); ++j)
      if (w.config.q[j] < m.joints[j].lower - 1e-9 || w.config.q[j] > m.joints[j].upper + 1e-9)
        return fail(i, "joint " + m.joints[j].name + " is out of its limits");
    // static equilibrium: base rows of g = sum J' F; joint torques tau = g - sum J' F
    const Eigen::VectorXd residual = d.gravity - generalized;
    const double e = residual.head<6>().cwiseAbs().maxCoeff();
    out.max_equilibrium_error = std::max(out.max_equilibrium_error, e);
    if (e > 1e-6) return fail(i, "the wrenches miss static equilibrium by " + std::to_string(e));
    for (int j = 0; j < m.nq(); ++j) {
      const double limit = m.joints[j].effort_limit;
      if (limit <= 0) continue;
      const double ratio = std::fabs(residual[6 + j]) / limit;
      out.max_torque_ratio = std::max(out.max_torque_ratio, ratio);
      if (std::fabs(residual[6 + j]) > limit + 1e-6)
        return fail(i, "joint " + m.joints[j].name + " needs " + std::to_string(residual[6 + j]) + " N m");
    }
    // collisions: contacts of the set may touch their supports, a hand the rail it takes or leaves
    std::vector<std::pair<int, int>> allowed;
    for (const auto& s : plan.sequence)
      for (const auto& k : s) {
        if (k.type == Contact::Type::kUnilateral && !in_set(set, k)) continue;
        for (int o : checker.obstacles_near(k.pose.p, k.type == Contact::Type::kUnilateral ? 0.005 : 0.05))
          allowed.emplace_back(m.frames[m.frame(k.end_effector)].body, o);
      }
    checker.set_allowed(allowed);
    checker.update(d);
    for (const auto& hit : checker.close_pairs(0.0)) {
      const std::string link = m.collisions[hit.shape].link;
      if (!((link == "l_foot" || link == "r_foot") && hit.distance > -0.002))
        return fail(i, "collision " + checker.describe(hit));
    }
  }
  return out;
}

}  // namespace mc::testing
