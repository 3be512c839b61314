#include "mc/force/force_distribution.hpp"

#include "mc/model/com_coordinates.hpp"
#include "mc/model/kinematics.hpp"

#include <stdexcept>

namespace mc {

const char* to_string(ForceDistributionResult::Status s) {
  switch (s) {
    case ForceDistributionResult::Status::kExact: return "feasible";
    case ForceDistributionResult::Status::kResidual: return "not quasi-statically feasible (e_qp > 0)";
    case ForceDistributionResult::Status::kInfeasible: return "contact model and torque limits contradict";
    case ForceDistributionResult::Status::kFailed: return "QP failed";
  }
  return "?";
}

void ForceDistribution::set_contacts(const Model& model, const Data& data, const std::vector<Contact>& contacts) {
  model_ = &model;
  contacts_ = contacts;
  int k = 0;
  for (const auto& c : contacts) k += c.dim();
  const int nv = model.nv();
  J_.resize(k, nv);
  Jf_.resize(6, nv);
  int row = 0;
  for (const auto& c : contacts) {
    frame_jacobian(model, data, model.frame(c.end_effector), Reference::kLocal, Jf_);
    J_.middleRows(row, c.dim()) = Jf_.topRows(c.dim());  // bilateral: the linear rows only
    row += c.dim();
  }
  to_com_jacobian(data, J_);
  // Objective weights, equality matrix and inequalities depend only on the contacts.
  qp_.H = Eigen::MatrixXd::Zero(k, k);
  row = 0;
  for (const auto& c : contacts) {
    for (int i = 0; i < c.dim(); ++i) {
      const bool tangential = c.type == Contact::Type::kUnilateral && i < 2;
      qp_.H(row + i, row + i) = 2.0 * (tangential ? options.tangential_weight
                                       : i < 3    ? options.force_weight
                                                  : options.torque_weight);
    }
    row += c.dim();
  }
  qp_.A_eq = J_.leftCols<6>().transpose();  // J_u'
  qp_.g.resize(k);
  qp_.b_eq.resize(6);
  limited_joints_.clear();
  if (options.torque_limits)
    for (int j = 0; j < model.nq(); ++j)
      if (model.joints[j].effort_limit > 0) limited_joints_.push_back(j);
  result_.wrenches.resize(contacts.size());
  for (size_t i = 0; i < contacts.size(); ++i) result_.wrenches[i].resize(contacts[i].dim());
  result_.tau.resize(model.nq());
  build_inequalities();
}

void ForceDistribution::scale_weights(const Eigen::VectorXd& factors) {
  if (factors.size() != qp_.H.rows()) throw std::invalid_argument("scale_weights: one factor per variable");
  qp_.H.diagonal().array() *= factors.array();
}

void ForceDistribution::build_inequalities() {
  const int k = num_variables();
  int rows = 0;
  for (const auto& c : contacts_) rows += num_inequalities(c);
  const int n_in = rows + 2 * static_cast<int>(limited_joints_.size());
  qp_.A_in.setZero(n_in, k);
  b_contacts_.resize(rows);
  qp_.b_in.resize(n_in);
  int r = 0, col = 0;
  for (const auto& c : contacts_) {
    const int mi = num_inequalities(c);
    contact_inequalities(c, qp_.A_in.block(r, col, mi, c.dim()), b_contacts_.segment(r, mi));
    r += mi;
    col += c.dim();
  }
  // (17): -tau_max <= -J_l' F + tau_offset <= tau_max; the bounds are set per solve.
  for (int j : limited_joints_) {
    qp_.A_in.row(r++) = -J_.col(6 + j).transpose();
    qp_.A_in.row(r++) = J_.col(6 + j).transpose();
  }
}

void ForceDistribution::set_torque_bounds(const Eigen::VectorXd& tau_offset) {
  const int rows = static_cast<int>(b_contacts_.size());
  qp_.b_in.head(rows) = b_contacts_;
  int r = rows;
  for (int j : limited_joints_) {
    const double limit = (contacts_.size() == 1 ? options.single_contact_torque_scale : 1.0) * options.torque_scale *
                         model_->joints[j].effort_limit;
    const double offset = tau_offset.size() ? tau_offset[j] : 0.0;
    qp_.b_in[r++] = limit - offset;
    qp_.b_in[r++] = limit + offset;
  }
}

const ForceDistributionResult& ForceDistribution::finish(const Eigen::VectorXd& F, const Vec6& w,
                                                         const Eigen::VectorXd& tau_offset) {
  ForceDistributionResult& r = result_;
  Vec6 residual = w;
  residual.noalias() -= qp_.A_eq * F;
  r.e_qp = residual.norm();
  r.tau.noalias() = -J_.rightCols(model_->nq()).transpose() * F;
  if (tau_offset.size()) r.tau += tau_offset;
  int row = 0;
  for (size_t i = 0; i < contacts_.size(); ++i) {
    r.wrenches[i] = F.segment(row, contacts_[i].dim());
    row += contacts_[i].dim();
  }
  return r;
}

const ForceDistributionResult& ForceDistribution::solve(const Vec6& w, const Eigen::VectorXd& desired,
                                                        const Eigen::VectorXd& tau_offset) {
  using Status = ForceDistributionResult::Status;
  ForceDistributionResult& r = result_;
  r.status = Status::kFailed;
  r.message.clear();
  r.qp_iterations = 0;
  if (!model_) {
    r.message = "no contacts set";
    return r;
  }
  const int k = num_variables();
  if ((desired.size() && desired.size() != k) || (tau_offset.size() && tau_offset.size() != model_->nq())) {
    r.message = "desired wrenches or torque offsets have the wrong size";
    return r;
  }
  solver_.options.warm_start = residual_solver_.options.warm_start = options.warm_start;
  set_torque_bounds(tau_offset);
  // (25): (F - F_d)' Q (F - F_d) = 1/2 F' H F - (H F_d)' F + const, with H = 2 Q
  if (desired.size()) {
    qp_.g.noalias() = qp_.H * desired;
    qp_.g = -qp_.g;
  } else {
    qp_.g.setZero();
  }
  qp_.b_eq = w;  // (26)
  const qp::Status s = solver_.solve(qp_.H, qp_.g, qp_.A_eq, qp_.b_eq, qp_.A_in, qp_.b_in);
  r.qp_iterations = solver_.iterations();
  if (s == qp::Status::kOptimal) {
    r.status = Status::kExact;
    return finish(solver_.x(), w, tau_offset);
  }
  if (s != qp::Status::kInfeasible) {
    r.message = std::string("force distribution QP: ") + qp::to_string(s) + ": " + solver_.message();
    return r;
  }
  // (18): minimize |w - J_u' F|^2 + eps F' Q F inside the same constraints.
  const double eps = 1e-8;
  H_res_.noalias() = 2.0 * qp_.A_eq.transpose() * qp_.A_eq;
  H_res_ += eps * qp_.H;
  g_res_.noalias() = -2.0 * qp_.A_eq.transpose() * w;
  g_res_ += eps * qp_.g;
  if (A_none_.cols() != k) A_none_.resize(0, k), b_none_.resize(0);
  const qp::Status s2 = residual_solver_.solve(H_res_, g_res_, A_none_, b_none_, qp_.A_in, qp_.b_in);
  r.qp_iterations += residual_solver_.iterations();
  if (s2 != qp::Status::kOptimal) {
    r.status = s2 == qp::Status::kInfeasible ? Status::kInfeasible : Status::kFailed;
    r.message = std::string("residual QP: ") + qp::to_string(s2) + ": " + residual_solver_.message();
    return r;
  }
  finish(residual_solver_.x(), w, tau_offset);
  r.status = r.e_qp <= options.exact_tolerance * (1.0 + w.norm()) ? Status::kExact : Status::kResidual;
  return r;
}

const ForceDistributionResult& ForceDistribution::quasi_static() {
  Vec6 w = Vec6::Zero();
  w.head<3>() = -model_->total_mass * model_->gravity;  // m g0
  return solve(w);
}

}  // namespace mc
