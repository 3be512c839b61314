#include "mc/cbirrt/closed_chain.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <stdexcept>

#include "mc/model/kinematics.hpp"

namespace mc {
namespace {

// J^+ v with J^+ = J' (J J')^-1 (damped slightly for safety near singularities)
Eigen::VectorXd pinv_times(const Eigen::MatrixXd& J, const Eigen::VectorXd& v) {
  const Eigen::MatrixXd JJt = J * J.transpose() + 1e-12 * Eigen::MatrixXd::Identity(J.rows(), J.rows());
  return J.transpose() * JJt.ldlt().solve(v);
}

}  // namespace

ClosedChain::ClosedChain(const Model& model, std::vector<Contact> contacts)
    : model_(model), contacts_(std::move(contacts)), data_(model), Ja_(6, model.nv()), Ji_(6, model.nv()) {
  if (contacts_.empty() || contacts_[0].type != Contact::Type::kUnilateral)
    throw std::invalid_argument("a closed chain needs a unilateral anchor contact first");
  for (const auto& c : contacts_) frames_.push_back(model.frame(c.end_effector));
  for (size_t i = 1; i < contacts_.size(); ++i) rows_ += contacts_[i].type == Contact::Type::kUnilateral ? 6 : 3;
  e_.resize(rows_);
  J_.resize(rows_, model.nq());
}

Configuration ClosedChain::anchored(const Eigen::VectorXd& q) {
  Configuration c;
  c.q = q;
  forward_kinematics(model_, data_, c);  // base at the origin
  const Pose anchor_in_base = data_.body[0].inverse() * frame_pose(model_, data_, frames_[0]);
  const Pose base = contacts_[0].pose * anchor_in_base.inverse();
  c.base_position = base.p;
  c.base_orientation = Eigen::Quaterniond(base.R).normalized();
  forward_kinematics(model_, data_, c);
  return c;
}

void ClosedChain::compute(const Eigen::VectorXd& q, bool with_jacobian) {
  anchored(q);
  const int nq = model_.nq();
  if (with_jacobian) frame_jacobian(model_, data_, frames_[0], Reference::kWorldAligned, Ja_);
  // base velocity that keeps the anchor still: J_a,b nu_b + J_a,q qdot = 0
  Eigen::Matrix<double, 6, Eigen::Dynamic> base_from_q;
  if (with_jacobian) base_from_q = -Ja_.leftCols<6>().partialPivLu().solve(Ja_.rightCols(nq));
  int r = 0;
  for (size_t i = 1; i < contacts_.size(); ++i) {
    const Contact& c = contacts_[i];
    const Pose X = frame_pose(model_, data_, frames_[i]);
    const int n = c.type == Contact::Type::kUnilateral ? 6 : 3;
    e_.segment<3>(r) = c.pose.p - X.p;
    if (n == 6) e_.segment<3>(r + 3) = log_so3(c.pose.R * X.R.transpose());
    if (with_jacobian) {
      frame_jacobian(model_, data_, frames_[i], Reference::kWorldAligned, Ji_);
      // rel J_{a,i}: the end effector's twist per qdot with the anchor held (eq. 20)
      J_.middleRows(r, n) = Ji_.topRows(n).rightCols(nq) + Ji_.topRows(n).leftCols<6>() * base_from_q;
    }
    r += n;
  }
}

void ClosedChain::error(const Eigen::VectorXd& q, Eigen::Ref<Eigen::VectorXd> e) {
  compute(q, false);
  e = e_;
}

void ClosedChain::jacobian(const Eigen::VectorXd& q, Eigen::Ref<Eigen::MatrixXd> J) {
  compute(q, true);
  J = J_;
}

Eigen::VectorXd ClosedChain::project_step(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  if (rows_ == 0) return dq;
  compute(q, true);
  return dq - pinv_times(J_, J_ * dq);  // (I - J^+ J) dq, eq. (22)
}

bool ClosedChain::correct(Eigen::VectorXd& q, double tolerance, int iterations) {
  if (rows_ == 0) return true;
  for (int k = 0; k < iterations; ++k) {
    compute(q, true);
    if (e_.cwiseAbs().maxCoeff() <= tolerance) return true;
    // J_multi dq = e: the minimum-norm correction
    q += pinv_times(J_, e_);
  }
  compute(q, false);
  return e_.cwiseAbs().maxCoeff() <= tolerance;
}

ChainValidity::ChainValidity(const Model& model, const std::vector<Contact>& contacts, CollisionChecker* checker,
                             double stability_tolerance)
    : model_(model), contacts_(contacts), checker_(checker), tolerance_(stability_tolerance), data_(model) {
  if (checker_) {
    for (const auto& c : contacts_)
      for (int o : checker_->contact_surfaces(c.pose, c.type == Contact::Type::kUnilateral))
        allowed_.emplace_back(model.frames[model.frame(c.end_effector)].body, o);
  }
}

void ChainValidity::allow_free(const std::vector<Contact>& contacts, double depth, double clearance, double near,
                               double near_clearance) {
  grazing_depth_ = depth, free_clearance_ = clearance, near_ = near, near_clearance_ = near_clearance;
  for (const auto& c : contacts) {
    const int frame = model_.frame(c.end_effector);
    const int body = model_.frames[frame].body;
    if (c.type == Contact::Type::kUnilateral) {
      auto it = std::find_if(free_feet_.begin(), free_feet_.end(), [&](const FreeFoot& f) { return f.body == body; });
      if (it == free_feet_.end()) it = free_feet_.insert(free_feet_.end(), FreeFoot{body, frame, {}, {}, {}});
      it->contacts.push_back(c.pose.p);
      it->poses.push_back(c.pose);
      if (checker_)
        for (int o : checker_->contact_surfaces(c.pose, true)) it->surfaces.push_back(o);
    } else if (checker_) {
      for (int o : checker_->contact_surfaces(c.pose.p, false)) allowed_.emplace_back(body, o);
    }
  }
}

std::string ChainValidity::check(const Configuration& config, double stability_tolerance) {
  constexpr double kOnPlacement = 1e-3;  // [m, rad] a free foot this near a placement stands on it
  for (int j = 0; j < model_.nq(); ++j) {
    const Joint& jt = model_.joints[j];
    if (jt.has_position_limits && (config.q[j] < jt.lower - 1e-9 || config.q[j] > jt.upper + 1e-9))
      return "joint " + jt.name + " beyond its limits";
  }
  forward_kinematics(model_, data_, config);
  if (checker_) {
    checker_->set_allowed(allowed_);
    checker_->update(data_);
    for (const auto& hit : checker_->close_pairs(free_feet_.empty() ? 0.0 : free_clearance_)) {
      const int body = model_.collisions[hit.shape].body;
      const auto foot =
          std::find_if(free_feet_.begin(), free_feet_.end(), [&](const FreeFoot& f) { return f.body == body; });
      if (foot == free_feet_.end()) {
        if (hit.distance < 0) return "collision " + checker_->describe(hit);
        continue;
      }
      const Pose X = frame_pose(model_, data_, foot->frame);
      bool near_contact = false, on_placement = false;
      for (const auto& c : foot->contacts) near_contact |= (X.p - c).norm() < near_;
      for (const Pose& c : foot->poses)
        on_placement |= (X.p - c.p).norm() < kOnPlacement && log_so3(X.R.transpose() * c.R).norm() < kOnPlacement;
      const bool own_surface =
          hit.environment && std::find(foot->surfaces.begin(), foot->surfaces.end(), hit.other) != foot->surfaces.end();
      if (on_placement && own_surface) continue;
      if (near_contact && own_surface) {
        if (hit.distance <= -grazing_depth_) return "collision " + checker_->describe(hit);
        continue;
      }
      if (hit.distance < (near_contact ? near_clearance_ : free_clearance_))
        return "swing foot clearance " + checker_->describe(hit);
    }
  }
  com_jacobian(model_, data_);
  force_.set_contacts(model_, data_, contacts_);
  const auto& r = force_.quasi_static();
  using Status = ForceDistributionResult::Status;
  if (!(r.status == Status::kExact || (r.status == Status::kResidual && r.e_qp <= stability_tolerance)))
    return "not quasi-statically stable (e_qp " + std::to_string(r.e_qp) + " N)";
  return "";
}

}  // namespace mc
