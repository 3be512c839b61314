// Passivity-based multi-contact balancing (Sec. VI, eqs. 23-28; Henze, Roa, Ott, IJRR 2016).
//
// End effectors are split into balancing ones, which generate the contact wrenches F_bal, and
// interaction ones (a swing foot, a hand moving to the rail), held by Cartesian compliances
// F_int. In the CoM coordinates of Sec. IV (velocities v_c = (xdot_c, w_b), then qdot):
//   F_c   = (K_t (x_c - x_c^d) + D_t (xdot_c - xdot_c^d), K_r log(R_b R_b^d') + D_r (w_b - w_b^d))
//   F_int = K_i (x_i - x_i^d) + D_i (xdot_i - xdot_i^d)   per interaction end effector, world axes
//   (25), (26)  F_bal = argmin (F - F^d)' Q (F - F^d)  s.t.  J_bal,u' F = m g0 - F_c - J_int,u' F_int,
//               the contact model (6)-(9) and the torque limits (17)
//   (27)  tau  = -J_bal,l' F_bal - J_int,l' F_int
//   (28)  tau' = tau + N_null tau_null,  tau_null = K_q (q^d - q) - D_q qdot,  N_null = I - J_l^+ J_l
//         (J_l: the joint columns of all balancing and interaction Jacobians)
// F_c and F_int are generalized spring-damper forces (they enter eq. 23 with a minus sign), so
// the closed loop is passive; no inertia matrix is needed.
//
// Contact switches without jerks: each balancing contact has a load scale s in [0, 1] (the
// ramp before a release or after a touch-down): its minimum normal force is s f_min and its
// deviation from F^d (which the plan ramps) is weighted by 1 + w_ramp (1 - s), so its load
// follows F^d down to zero or up from it. An end effector may be both balancing and held by an
// interaction compliance (plan_reference.hpp does so for soles being loaded or unloaded).
#pragma once

#include <Eigen/Cholesky>
#include <memory>
#include <string>
#include <vector>

#include "mc/force/centred_wrenches.hpp"
#include "mc/force/force_distribution.hpp"
#include "mc/model/com_coordinates.hpp"

namespace mc {

struct BalanceGains {
  Vec3 com_stiffness = Vec3(1500, 1500, 3000);  // K_t [N/m]
  Vec3 com_damping = Vec3(250, 250, 400);       // D_t [N s/m]
  Vec3 hip_stiffness = Vec3(400, 400, 300);     // K_r [N m/rad]
  Vec3 hip_damping = Vec3(40, 40, 30);          // D_r [N m s/rad]
  double interaction_stiffness = 1500;          // K_i translational [N/m]
  double interaction_damping = 60;              // [N s/m]
  double interaction_rot_stiffness = 20;        // [N m/rad]
  double interaction_rot_damping = 0.5;         // [N m s/rad] (more is unstable on a light wrist at 1 kHz)
  // K_q, D_q of the null-space compliance, per joint in proportion to its effort limit (light
  // wrists get soft gains: a stiff damper on a small inertia is unstable at 1 kHz)
  double joint_stiffness = 0.25;  // K_q,j = joint_stiffness * effort_limit_j [N m/rad]
  double joint_damping = 0.003;   // D_q,j = joint_damping * effort_limit_j [N m s/rad]
  double ramp_weight = 200;       // w_ramp
  // the centre of pressure is kept this far inside each sole (x, y) [m]: a foot loaded at its
  // edge rolls onto the edge and slides
  Eigen::Vector2d cop_margin = Eigen::Vector2d(0.02, 0.01);
  // scales mu~ of eq. (8): a sole on a few contact points resists far less torsion than its
  // area suggests, and a lightly loaded foot then spins about its normal
  double torsional_friction_scale = 0.25;
  // Each sole's moments are weighed in (25) by the centre of pressure they make at its planned
  // load (centred_wrenches.hpp): a moment putting it on its rectangle's edge costs as much as
  // edge_force_share of m g in force. Without it the compliance wrench went where moments are cheapest, onto
  // a sole carrying 40 N, whose centre of pressure sat on its corner while the sole spun about it.
  // edge_force_share 0: every moment weighs torque_weight.
  CentredWrenchOptions cop_weights;
};

// What the controller tracks at one instant (from a plan, or a fixed stance).
struct BalanceReference {
  Vec3 com = Vec3::Zero(), com_velocity = Vec3::Zero();
  Mat3 hip_rotation = Mat3::Identity();
  Vec3 hip_angular_velocity = Vec3::Zero();
  Eigen::VectorXd q;  // posture of the null-space compliance (nq)
  struct Balancing {
    Contact contact;          // end effector and contact model; its pose is not used
    Eigen::VectorXd desired;  // F^d (contact frame), dim()
    double load_scale = 1.0;  // s
  };
  std::vector<Balancing> balancing;
  struct Interaction {
    std::string end_effector;
    Pose pose;                     // desired, world
    Vec6 velocity = Vec6::Zero();  // desired (linear, angular), world axes
    bool orientation = true;       // hands on a rail: position only
    double gain_scale = 1.0;       // multiplies its stiffness and damping
  };
  std::vector<Interaction> interaction;
};

struct BalanceOutput {
  Eigen::VectorXd tau;                    // tau' of eq. (28), within the effort limits
  std::vector<Eigen::VectorXd> wrenches;  // F_bal per balancing contact
  Vec6 F_c = Vec6::Zero();
  Vec3 com_error = Vec3::Zero();     // x_c^d - x_c
  Vec3 hip_error = Vec3::Zero();     // rotation vector of R_b^d R_b'
  double max_interaction_error = 0;  // [m]
  double qp_residual = 0;            // |residual of eq. (26)| [N]
  int qp_iterations = 0;
  ForceDistributionResult::Status status = ForceDistributionResult::Status::kFailed;
  std::string message;
  bool ok() const { return status == ForceDistributionResult::Status::kExact; }
};

// A tick allocates nothing once the workspace of its reference's shape (the number and kinds
// of balancing contacts and the interaction rows) exists: each shape gets its own, made the
// first time it is met or ahead of time by prepare() (the supervisor prepares every shape of a
// plan when it takes the plan over), so a contact switch does not allocate either.
class BalanceController {
 public:
  BalanceController(const Model& model, BalanceGains gains = {}, ForceDistributionOptions force = {});

  // One control tick from the measured configuration and velocity nu = (v_b, w_b, qdot).
  const BalanceOutput& compute(const Configuration& config, const Eigen::VectorXd& nu, const BalanceReference& ref);
  // Makes the workspace of `ref`'s shape, so that compute() on it does not allocate.
  void prepare(const BalanceReference& ref);
  // Forgets every warm start: the ticks that follow are those of a fresh controller.
  void reset() {
    for (auto& w : workspaces_) w->force.reset_warm_start();
  }

  const BalanceGains& gains() const { return gains_; }
  BalanceGains& gains() { return gains_; }
  const Data& data() const { return data_; }

 private:
  struct Workspace {  // everything whose size depends on the reference's shape
    int balancing = 0, k = 0, k_int = 0;
    ForceDistribution force;
    BalanceOutput out;
    std::vector<Contact> contacts;
    Eigen::MatrixXd J_int, J_all_l, JJt;
    Eigen::LDLT<Eigen::MatrixXd> ldlt;
    Eigen::VectorXd F_int, desired, weights, projected, y;
  };
  Workspace& workspace(const BalanceReference& ref);

  const Model& model_;
  BalanceGains gains_;
  ForceDistributionOptions force_options_;
  Data data_;
  std::vector<std::unique_ptr<Workspace>> workspaces_;
  Mat6X Jf_;
  Eigen::VectorXd nu_c_, tau_offset_, tau_null_;
};

}  // namespace mc
