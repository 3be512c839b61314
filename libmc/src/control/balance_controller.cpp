#include "mc/control/balance_controller.hpp"

#include <Eigen/Cholesky>

#include "mc/model/kinematics.hpp"

namespace mc {

BalanceController::BalanceController(const Model& model, BalanceGains gains, ForceDistributionOptions force)
    : model_(model),
      gains_(gains),
      force_options_(force),
      data_(model),
      Jf_(6, model.nv()),
      nu_c_(model.nv()),
      tau_offset_(model.nq()),
      tau_null_(model.nq()) {}

BalanceController::Workspace& BalanceController::workspace(const BalanceReference& ref) {
  int k = 0, k_int = 0;
  for (const auto& b : ref.balancing) k += b.contact.dim();
  for (const auto& i : ref.interaction) k_int += i.orientation ? 6 : 3;
  const int balancing = static_cast<int>(ref.balancing.size());
  for (const auto& w : workspaces_)
    if (w->balancing == balancing && w->k == k && w->k_int == k_int) return *w;
  auto w = std::make_unique<Workspace>();
  const int nv = model_.nv(), nq = model_.nq();
  w->balancing = balancing, w->k = k, w->k_int = k_int;
  w->force.options = force_options_;
  w->out.tau = Eigen::VectorXd::Zero(nq);
  w->out.wrenches.resize(ref.balancing.size());
  for (size_t c = 0; c < ref.balancing.size(); ++c) w->out.wrenches[c].resize(ref.balancing[c].contact.dim());
  w->contacts.resize(ref.balancing.size());
  w->J_int.resize(k_int, nv), w->F_int.resize(k_int);
  w->J_all_l.resize(k + k_int, nq), w->JJt.resize(k + k_int, k + k_int),
      w->ldlt = Eigen::LDLT<Eigen::MatrixXd>(k + k_int);
  w->projected.resize(k + k_int), w->y.resize(k + k_int);
  w->desired.resize(k), w->weights.resize(k);
  workspaces_.push_back(std::move(w));
  return *workspaces_.back();
}

void BalanceController::prepare(const BalanceReference& ref) {
  const size_t known = workspaces_.size();
  Workspace& w = workspace(ref);
  if (w.k == 0 || workspaces_.size() == known) return;  // a shape met before is ready
  // the force distribution sizes its QP on the first contacts it is given: give it these
  for (size_t c = 0; c < ref.balancing.size(); ++c) w.contacts[c] = ref.balancing[c].contact;
  forward_kinematics(model_, data_, Configuration::neutral(model_));
  com_jacobian(model_, data_);
  w.force.set_contacts(model_, data_, w.contacts);
  w.force.scale_weights(Eigen::VectorXd::Ones(w.k));
  Vec6 gravity = Vec6::Zero();
  gravity.head<3>() = -model_.total_mass * model_.gravity;
  w.force.solve(gravity, Eigen::VectorXd::Zero(w.k), Eigen::VectorXd::Zero(model_.nq()));
}

const BalanceOutput& BalanceController::compute(const Configuration& config, const Eigen::VectorXd& nu,
                                                const BalanceReference& ref) {
  const int nq = model_.nq();
  Workspace& ws = workspace(ref);
  BalanceOutput& out = ws.out;
  forward_kinematics(model_, data_, config);
  com_jacobian(model_, data_);
  com_velocity(data_, nu, nu_c_);  // (xdot_c, w_b, qdot)
  const Mat3& R_b = data_.body[0].R;

  // ----- F_c: CoM translational and hip rotational compliance
  out.com_error = ref.com - data_.com;
  out.hip_error = log_so3(ref.hip_rotation * R_b.transpose());
  out.F_c.head<3>() = gains_.com_stiffness.cwiseProduct(-out.com_error) +
                      gains_.com_damping.cwiseProduct(nu_c_.head<3>() - ref.com_velocity);
  out.F_c.tail<3>() = gains_.hip_stiffness.cwiseProduct(-out.hip_error) +
                      gains_.hip_damping.cwiseProduct(nu_c_.segment<3>(3) - ref.hip_angular_velocity);

  // ----- F_int: interaction compliances, world axes, with their Jacobians in CoM coordinates
  const int k_int = ws.k_int;
  out.max_interaction_error = 0;
  int row = 0;
  for (const auto& i : ref.interaction) {
    const int f = model_.frame(i.end_effector);
    const Pose X = frame_pose(model_, data_, f);
    frame_jacobian(model_, data_, f, Reference::kWorldAligned, Jf_);
    const int n = i.orientation ? 6 : 3;
    ws.J_int.middleRows(row, n) = Jf_.topRows(n);
    Vec6 twist;  // hip coordinates: the same twist
    twist.noalias() = Jf_ * nu;
    const Vec3 e = X.p - i.pose.p;
    out.max_interaction_error = std::max(out.max_interaction_error, e.norm());
    const double g = i.gain_scale;
    ws.F_int.segment<3>(row) =
        g * (gains_.interaction_stiffness * e + gains_.interaction_damping * (twist.head<3>() - i.velocity.head<3>()));
    if (n == 6)
      ws.F_int.segment<3>(row + 3) = g * (gains_.interaction_rot_stiffness * log_so3(X.R * i.pose.R.transpose()) +
                                          gains_.interaction_rot_damping * (twist.tail<3>() - i.velocity.tail<3>()));
    row += n;
  }
  if (k_int) to_com_jacobian(data_, ws.J_int);

  // ----- (25), (26): the force distribution over the balancing contacts, with the load ramps
  const int k = ws.k;
  for (size_t c = 0; c < ref.balancing.size(); ++c) {
    const auto& b = ref.balancing[c];
    Contact& contact = ws.contacts[c];
    contact = b.contact;
    contact.min_normal_force *= std::clamp(b.load_scale, 0.0, 1.0);
    contact.torsional_friction *= gains_.torsional_friction_scale;
    if (contact.type == Contact::Type::kUnilateral) {
      const Eigen::Vector2d mid = 0.5 * (contact.rect_min + contact.rect_max);
      contact.rect_min = (contact.rect_min + gains_.cop_margin).cwiseMin(mid);
      contact.rect_max = (contact.rect_max - gains_.cop_margin).cwiseMax(mid);
    }
  }
  if (k) ws.force.set_contacts(model_, data_, ws.contacts);
  row = 0;
  const double weight = model_.total_mass * model_.gravity.norm();
  for (size_t c = 0; c < ref.balancing.size(); ++c) {
    const auto& b = ref.balancing[c];
    const int n = b.contact.dim();
    if (b.desired.size() == n) {
      ws.desired.segment(row, n) = b.desired;
    } else {
      ws.desired.segment(row, n).setZero();
    }
    ws.weights.segment(row, n).setConstant(1.0 + gains_.ramp_weight * (1.0 - std::clamp(b.load_scale, 0.0, 1.0)));
    const CentredWrenchOptions& cop = gains_.cop_weights;
    if (n == 6 && cop.edge_force_share > 0) {  // moments weighed by the CoP they make at F^d's load
      const double fz = std::max(ws.desired[row + 2], cop.min_normal_share * weight);
      ws.weights.segment<3>(row + 3).array() *=
          centred_moment_factors(ws.contacts[c], fz, cop.edge_force_share * weight, force_options_.torque_weight)
              .array();
    }
    row += n;
  }
  if (k) ws.force.scale_weights(ws.weights);
  Vec6 w = Vec6::Zero();
  w.head<3>() = -model_.total_mass * model_.gravity;  // m g0
  w -= out.F_c;
  tau_offset_.setZero();
  if (k_int) {
    w.noalias() -= ws.J_int.leftCols<6>().transpose() * ws.F_int;
    tau_offset_.noalias() -= ws.J_int.rightCols(nq).transpose() * ws.F_int;  // (27), interaction part
  }

  // ----- (28): joint compliance in the null space of the contact and interaction tasks
  if (k) ws.J_all_l.topRows(k) = ws.force.jacobian().rightCols(nq);
  if (k_int) ws.J_all_l.bottomRows(k_int) = ws.J_int.rightCols(nq);
  for (int j = 0; j < nq; ++j) {
    const double effort = model_.joints[j].effort_limit > 0 ? model_.joints[j].effort_limit : 100.0;
    tau_null_[j] = effort * (gains_.joint_stiffness * (ref.q.size() == nq ? ref.q[j] - config.q[j] : 0.0) -
                             gains_.joint_damping * nu[6 + j]);
  }
  if (ws.J_all_l.rows() > 0) {  // N_null = I - J' (J J' + 1e-6 I)^-1 J
    ws.JJt.noalias() = ws.J_all_l * ws.J_all_l.transpose();
    ws.JJt.diagonal().array() += 1e-6;
    ws.ldlt.compute(ws.JJt);
    ws.projected.noalias() = ws.J_all_l * tau_null_;
    ws.y = ws.ldlt.solve(ws.projected);
    tau_null_.noalias() -= ws.J_all_l.transpose() * ws.y;
  }
  tau_offset_ += tau_null_;
  // The interaction and null-space torques are secondary: they never take a joint past 90% of
  // its limit, so that (17) keeps room for the contact wrenches (joints the contacts hardly move,
  // like the wrists, would otherwise make the QP infeasible).
  for (int j = 0; j < nq; ++j) {
    const double limit = model_.joints[j].effort_limit;
    if (limit > 0) tau_offset_[j] = std::clamp(tau_offset_[j], -0.9 * limit, 0.9 * limit);
  }

  if (k == 0) {
    out.status = ForceDistributionResult::Status::kFailed;
    out.message = "no balancing contact";
    out.tau = tau_offset_;
    return out;
  }
  const ForceDistributionResult& r = ws.force.solve(w, ws.desired, tau_offset_);
  out.status = r.status;
  if (r.message.empty()) {
    out.message.clear();
  } else {
    out.message = r.message;
  }
  out.qp_iterations = r.qp_iterations;
  out.qp_residual = r.e_qp;
  for (size_t c = 0; c < r.wrenches.size(); ++c) out.wrenches[c] = r.wrenches[c];
  if (r.status == ForceDistributionResult::Status::kExact || r.status == ForceDistributionResult::Status::kResidual) {
    out.tau = r.tau;  // (27) + offsets: -J_bal,l' F_bal - J_int,l' F_int + N tau_null
  } else {
    out.tau = tau_offset_;
  }
  for (int j = 0; j < nq; ++j) {
    const double limit = model_.joints[j].effort_limit;
    if (limit > 0) out.tau[j] = std::clamp(out.tau[j], -limit, limit);
  }
  return out;
}

}  // namespace mc
