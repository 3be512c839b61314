// Force distribution over a contact set: one implementation for the planner's quasi-static
// stability check (Sec. V-B, eqs. (17), (18)) and the controller's wrench distribution
// (Sec. VI, eqs. (25)-(27)).
//
// All in the CoM coordinates of Sec. IV (com_coordinates.hpp). Each contact i contributes a
// Jacobian J_i (dim_i x nv) mapping (v_c, qdot) to the end effector's twist in its own frame,
// so that its wrench F_i (contact frame) enters the dynamics as J_i' F_i. With J_u, J_l the
// base and joint columns:
//   (26)  J_u' F = w                 w = m g0 for the planner; m g0 - F_c - J_int,u' F_int
//                                    for the controller
//   (25)  min (F - F_d)' Q (F - F_d)  subject to the contact model (6)-(9) of every contact
//   (17)  |tau| <= tau_max with tau = -J_l' F + tau_offset                          (27)
// When (26) cannot hold inside the constraints, the distribution instead minimizes the
// residual e_qp = |w - J_u' F| of eq. (18) (with a 1e-8 relative regularization of F) and
// reports it. tau are the joint torques that realise F (27); in CoM coordinates the joints
// carry no gravity term, so these are the full quasi-static torques.
//
// Sign convention: F_i is the wrench the environment exerts on the robot.
#pragma once

#include <vector>

#include "mc/contact/contact_model.hpp"
#include "mc/model/data.hpp"
#include "mc/qp/qp_solver.hpp"

namespace mc {

using Vec6 = Eigen::Matrix<double, 6, 1>;

struct ForceDistributionOptions {
  double force_weight = 1.0;      // diagonal of Q for force components [1/N^2]
  double tangential_weight = 10;  // ... for the tangential forces of unilateral contacts: no squeezing
                                  // of the feet against each other to the friction limits
  double torque_weight = 10.0;    // diagonal of Q for moment components [1/(N m)^2]
  bool torque_limits = true;      // eq. (17) with the model's effort limits (joints without one are free)
  // ... scaled by this when a single contact holds the robot: eq. (26) then fixes its wrench, and
  // a joint the plan loads to its limit leaves a controller no torque for its compliance (a
  // planner keeps the rest for the controller; with more contacts it can shift load instead)
  double single_contact_torque_scale = 1;
  double torque_scale = 1;        // every joint's limit of eq. (17) is scaled by this (with the above)
  double exact_tolerance = 1e-9;  // e_qp below this (relative to |w|) counts as an exact solution
  // Start each QP from the previous solve's active set (qp::Options::warm_start): the same
  // answer in fewer iterations when a QP repeats with small changes (a controller's ticks, the
  // stance IK's finite differences).
  bool warm_start = true;
};

struct ForceDistributionResult {
  enum class Status {
    kExact,       // (26) holds: the stance is quasi-statically feasible
    kResidual,    // (26) cannot hold: F minimizes e_qp > 0
    kInfeasible,  // even the residual problem has no solution (contact model vs torque limits)
    kFailed,      // the QP failed (see message)
  };
  Status status = Status::kFailed;
  std::vector<Eigen::VectorXd> wrenches;  // F_i per contact, in its contact frame
  Eigen::VectorXd tau;                    // joint torques (27)
  double e_qp = 0;                        // eq. (18)
  int qp_iterations = 0;
  std::string message;
  bool feasible() const { return status == Status::kExact; }
};
const char* to_string(ForceDistributionResult::Status s);

class ForceDistribution {
 public:
  ForceDistributionOptions options;

  // Contact Jacobians in CoM coordinates from the current kinematics: `data` must hold
  // forward_kinematics and com_jacobian of the configuration. Each contact's wrench axes are
  // those of its end-effector frame as the robot holds it.
  void set_contacts(const Model& model, const Data& data, const std::vector<Contact>& contacts);
  // Scales Q of eq. (25) per variable (after set_contacts; one factor per wrench component).
  void scale_weights(const Eigen::VectorXd& factors);

  // Solves (25)-(27) for the required base wrench w. desired: F_d stacked (empty: zero);
  // tau_offset: torques added to -J_l' F before the limits (empty: zero).
  // The result is kept until the next solve (no allocation while the contact set stays).
  const ForceDistributionResult& solve(const Vec6& w, const Eigen::VectorXd& desired = {},
                                       const Eigen::VectorXd& tau_offset = {});

  // The next solve starts cold, as the first did (warm starts change answers only to rounding,
  // but a run that must be bit-identical to another must not inherit an earlier history).
  void reset_warm_start() {
    solver_.reset_warm_start();
    residual_solver_.reset_warm_start();
  }

  // w = m g0 of the quasi-static planner, eqs. (17), (18).
  const ForceDistributionResult& quasi_static();

  // The contact Jacobians (rows stacked in contact order, dim_i rows each), CoM coordinates.
  const Eigen::MatrixXd& jacobian() const { return J_; }
  int num_variables() const { return static_cast<int>(J_.rows()); }

  // The QP of the last solve, for benchmarks against reference solvers.
  struct Qp {
    Eigen::MatrixXd H, A_eq, A_in;
    Eigen::VectorXd g, b_eq, b_in;
  };
  const Qp& last_qp() const { return qp_; }

 private:
  void build_inequalities();  // contact model and torque-limit rows: once per contact set
  void set_torque_bounds(const Eigen::VectorXd& tau_offset);
  const ForceDistributionResult& finish(const Eigen::VectorXd& F, const Vec6& w, const Eigen::VectorXd& tau_offset);

  const Model* model_ = nullptr;
  std::vector<Contact> contacts_;
  std::vector<int> limited_joints_;  // joints with an effort limit, for eq. (17)
  ForceDistributionResult result_;
  Eigen::MatrixXd J_;  // k x nv
  Mat6X Jf_;
  Qp qp_;
  qp::Solver solver_, residual_solver_;
  Eigen::MatrixXd H_res_, A_none_;
  Eigen::VectorXd g_res_, b_none_, b_contacts_;
};

}  // namespace mc
