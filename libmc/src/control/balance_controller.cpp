#include "mc/control/balance_controller.hpp"

#include <Eigen/Cholesky>

#include "mc/model/kinematics.hpp"

namespace mc {

BalanceController::BalanceController(const Model& model, BalanceGains gains, ForceDistributionOptions force)
    : model_(model), gains_(gains), data_(model), Jf_(6, model.nv()) {
  force_.options = force;
  out_.tau = Eigen::VectorXd::Zero(model.nq());
}

const BalanceOutput& BalanceController::compute(const Configuration& config, const Eigen::VectorXd& nu,
                                                const BalanceReference& ref) {
  const int nv = model_.nv(), nq = model_.nq();
  forward_kinematics(model_, data_, config);
  com_jacobian(model_, data_);
  const Eigen::VectorXd nu_c = com_velocity(data_, nu);  // (xdot_c, w_b, qdot)
  const Mat3& R_b = data_.body[0].R;

  // ----- F_c: CoM translational and hip rotational compliance
  out_.com_error = ref.com - data_.com;
  out_.hip_error = log_so3(ref.hip_rotation * R_b.transpose());
  out_.F_c.head<3>() = gains_.com_stiffness.cwiseProduct(-out_.com_error) +
                       gains_.com_damping.cwiseProduct(nu_c.head<3>() - ref.com_velocity);
  out_.F_c.tail<3>() = gains_.hip_stiffness.cwiseProduct(-out_.hip_error) +
                       gains_.hip_damping.cwiseProduct(nu_c.segment<3>(3) - ref.hip_angular_velocity);

  // ----- F_int: interaction compliances, world axes, with their Jacobians in CoM coordinates
  int k_int = 0;
  for (const auto& i : ref.interaction) k_int += i.orientation ? 6 : 3;
  J_int_.resize(k_int, nv);
  F_int_.resize(k_int);
  out_.max_interaction_error = 0;
  int row = 0;
  for (const auto& i : ref.interaction) {
    const int f = model_.frame(i.end_effector);
    const Pose X = frame_pose(model_, data_, f);
    frame_jacobian(model_, data_, f, Reference::kWorldAligned, Jf_);
    const int n = i.orientation ? 6 : 3;
    J_int_.middleRows(row, n) = Jf_.topRows(n);
    const Vec6 twist = Jf_ * nu;  // hip coordinates: the same twist
    const Vec3 e = X.p - i.pose.p;
    out_.max_interaction_error = std::max(out_.max_interaction_error, e.norm());
    const double g = i.gain_scale;
    F_int_.segment<3>(row) =
        g * (gains_.interaction_stiffness * e + gains_.interaction_damping * (twist.head<3>() - i.velocity.head<3>()));
    if (n == 6)
      F_int_.segment<3>(row + 3) = g * (gains_.interaction_rot_stiffness * log_so3(X.R * i.pose.R.transpose()) +
                                        gains_.interaction_rot_damping * (twist.tail<3>() - i.velocity.tail<3>()));
    row += n;
  }
  if (k_int) to_com_jacobian(data_, J_int_);

  // ----- (25), (26): the force distribution over the balancing contacts, with the load ramps
  contacts_.clear();
  int k = 0;
  for (const auto& b : ref.balancing) {
    Contact c = b.contact;
    c.min_normal_force *= std::clamp(b.load_scale, 0.0, 1.0);
    c.torsional_friction *= gains_.torsional_friction_scale;
    if (c.type == Contact::Type::kUnilateral) {
      const Eigen::Vector2d mid = 0.5 * (c.rect_min + c.rect_max);
      c.rect_min = (c.rect_min + gains_.cop_margin).cwiseMin(mid);
      c.rect_max = (c.rect_max - gains_.cop_margin).cwiseMax(mid);
    }
    contacts_.push_back(c);
    k += c.dim();
  }
  force_.set_contacts(model_, data_, contacts_);
  desired_.resize(k);
  weights_.resize(k);
  row = 0;
  for (const auto& b : ref.balancing) {
    const int n = b.contact.dim();
    desired_.segment(row, n) = b.desired.size() == n ? b.desired : Eigen::VectorXd::Zero(n);
    weights_.segment(row, n).setConstant(1.0 + gains_.ramp_weight * (1.0 - std::clamp(b.load_scale, 0.0, 1.0)));
    row += n;
  }
  force_.scale_weights(weights_);
  Vec6 w = Vec6::Zero();
  w.head<3>() = -model_.total_mass * model_.gravity;  // m g0
  w -= out_.F_c;
  Eigen::VectorXd tau_offset = Eigen::VectorXd::Zero(nq);
  if (k_int) {
    w -= J_int_.leftCols<6>().transpose() * F_int_;
    tau_offset -= J_int_.rightCols(nq).transpose() * F_int_;  // (27), interaction part
  }

  // ----- (28): joint compliance in the null space of the contact and interaction tasks
  J_all_l_.resize(force_.num_variables() + k_int, nq);
  J_all_l_.topRows(force_.num_variables()) = force_.jacobian().rightCols(nq);
  if (k_int) J_all_l_.bottomRows(k_int) = J_int_.rightCols(nq);
  Eigen::VectorXd tau_null(nq);
  for (int j = 0; j < nq; ++j) {
    const double effort = model_.joints[j].effort_limit > 0 ? model_.joints[j].effort_limit : 100.0;
    tau_null[j] = effort * (gains_.joint_stiffness * (ref.q.size() == nq ? ref.q[j] - config.q[j] : 0.0) -
                            gains_.joint_damping * nu[6 + j]);
  }
  if (J_all_l_.rows() > 0) {
    const Eigen::MatrixXd JJt =
        J_all_l_ * J_all_l_.transpose() + 1e-6 * Eigen::MatrixXd::Identity(J_all_l_.rows(), J_all_l_.rows());
    tau_null -= J_all_l_.transpose() * JJt.ldlt().solve(J_all_l_ * tau_null);  // N_null = I - J^+ J
  }
  tau_offset += tau_null;
  // The interaction and null-space torques are secondary: they never take a joint past 90% of
  // its limit, so that (17) keeps room for the contact wrenches (joints the contacts hardly move,
  // like the wrists, would otherwise make the QP infeasible).
  for (int j = 0; j < nq; ++j) {
    const double limit = model_.joints[j].effort_limit;
    if (limit > 0) tau_offset[j] = std::clamp(tau_offset[j], -0.9 * limit, 0.9 * limit);
  }

  if (k == 0) {
    out_.status = ForceDistributionResult::Status::kFailed;
    out_.message = "no balancing contact";
    out_.wrenches.clear();
    out_.tau = tau_offset;
    return out_;
  }
  const ForceDistributionResult& r = force_.solve(w, desired_, tau_offset);
  out_.status = r.status;
  out_.message = r.message;
  out_.qp_iterations = r.qp_iterations;
  out_.qp_residual = r.e_qp;
  out_.wrenches = r.wrenches;
  if (r.status == ForceDistributionResult::Status::kExact || r.status == ForceDistributionResult::Status::kResidual) {
    out_.tau = r.tau;  // (27) + offsets: -J_bal,l' F_bal - J_int,l' F_int + N tau_null
  } else {
    out_.tau = tau_offset;
  }
  for (int j = 0; j < nq; ++j) {
    const double limit = model_.joints[j].effort_limit;
    if (limit > 0) out_.tau[j] = std::clamp(out_.tau[j], -limit, limit);
  }
  return out_;
}

}  // namespace mc
