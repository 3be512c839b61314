// Stances by hierarchical inverse kinematics (Sec. V-B, eqs. 10-16).
//
// The unknown is y = (x_c, R_b, q) in the CoM coordinates of Sec. IV. One step is
//   (11)-(15)  dy = K J0^+ dx + N0 dy_1,  dy_l = K_l J_l^+ e_l + N_l dy_{l+1},  dy_L = K_L J_L^+ e_L
// with level 0 the contact frames of the set (eq. 10: dx = x_d - x(y)) and lower levels, in a
// configurable order, the constraints of Sec. V-A:
//   - joint position limits (analytic Jacobian; rows only where a limit is violated; a joint
//     merely within a margin of its limit is pushed back at the singularity level),
//   - quasi-static stability: e_qp of eq. (18), from the force distribution with the contact
//     model (6)-(9) and the torque limits (17), as the inequality e_qp <= 0 with a
//     finite-difference Jacobian along the motions that keep the contact frames (eq. 18 used
//     in eq. 16),
//   - self-collision and environment-collision avoidance (FCL signed distances between capsules,
//     boxes and spheres; a pair closer than `collision_distance` is pushed apart along the
//     finite-difference gradient of its penetration-signed distance),
//   - singularity avoidance (analytic): named joints stay a margin away from their singular
//     position (stretched knees and elbows),
//   - a weak attraction to a reference posture (the previous stance).
// The inequality of eq. (18) ends the search on the boundary of the stable region, where the
// quasi-static distribution needs every sole's centre of pressure on its margin, so that any
// error of the controller's CoM or of the perceived footholds puts it past the margin. Once a
// stance is found it is therefore moved on, along the motions that keep it a stance (frames,
// stability, limits, clearance), toward one that a tighter contact model also holds (the
// `robustness` options): descent on that model's e_qp, as far as it goes.
// A backtracking line search along dy decreases a merit function that weighs the levels by
// priority; when progress stalls, the search restarts from growing random perturbations
// (seeded: the same seed gives the same stance). Feet may touch the surfaces they stand on and
// a hand the rail it holds; nothing else may touch.
#pragma once

#include <functional>
#include <random>
#include <string>
#include <vector>

#include "mc/collision/collision_checker.hpp"
#include "mc/contact/contact_model.hpp"
#include "mc/force/force_distribution.hpp"
#include "mc/model/com_coordinates.hpp"

namespace mc {

struct StanceOptions {
  enum class Level { kJointLimits, kSelfCollision, kEnvironmentCollision, kStability, kSingularity, kPosture };
  std::vector<Level> levels = {Level::kJointLimits, Level::kSelfCollision, Level::kEnvironmentCollision,
                               Level::kStability,   Level::kSingularity,   Level::kPosture};

  double gain = 1.0;                                                  // K of level 0
  std::vector<double> level_gains = {1.0, 1.0, 1.0, 1.0, 0.5, 0.05};  // K_l in the order of `levels`
  double collision_distance = 0.01;          // [m] wanted clearance between shapes that must not touch
  double damping = 1e-6;                     // of the pseudo-inverses, J^+ = J' (J J' + d^2 I)^-1
  double joint_limit_margin = 0.02;          // [rad] a joint closer than this to a limit is pushed back
  std::vector<std::string> singular_joints;  // joints whose zero is singular (knees, elbows)
  double singularity_margin = 0.15;          // [rad]
  double position_tolerance = 1e-5;          // [m] contact frames reached
  double orientation_tolerance = 1e-5;       // [rad]
  double stability_tolerance = 1e-6;         // e_qp accepted as zero [N]
  int max_iterations = 400;
  int max_restarts = 8;
  double perturbation = 0.05;  // [rad] first restart's random joint offsets; doubles each time
  uint64_t seed = 1;
  ForceDistributionOptions force;
  // The tighter model of the robustness pass: each sole's CoP rectangle scaled about its centre
  // by cop_scale, its friction by friction_scale, every joint's torque limit by torque_scale.
  // iterations = 0 or all scales 1: no pass (a stance on the boundary, as the paper's).
  struct Robustness {
    double cop_scale = 0.5;
    double friction_scale = 0.7;
    double torque_scale = 0.85;
    int iterations = 30;
    double max_step = 0.05;  // [m, rad] largest component of one step
  } robustness;
};

struct StanceResult {
  enum class Status { kOk, kContactsNotReached, kUnstable, kJointLimits, kCollision };
  Status status = Status::kContactsNotReached;
  ComConfiguration y;
  Configuration config;
  std::vector<Eigen::VectorXd> wrenches;  // per contact, from the force distribution
  Eigen::VectorXd tau;
  double e_qp = 0;
  double robust_e_qp = -1;  // e_qp of the robustness pass's tighter model at y [N]; 0: it holds y too; -1: no pass
  double position_error = 0, orientation_error = 0;
  double clearance = 0;  // smallest distance between shapes that must not touch [m]
  int iterations = 0, restarts = 0;
  std::string message;  // on failure: which constraint could not be met, and by how much
  bool ok() const { return status == Status::kOk; }
};
const char* to_string(StanceResult::Status s);

class StanceSolver {
 public:
  explicit StanceSolver(const Model& model, StanceOptions options = {});
  // Collision constraints against this checker's robot and obstacles; none when null.
  void set_collision_checker(CollisionChecker* checker) { collision_ = checker; }

  // A stance for `contacts` starting from `initial` (and attracted to `reference` when given,
  // the previous stance of a sequence). `support`, when given, is the contact set that must
  // hold the robot (stability); by default `contacts` itself. A configuration shared by two
  // consecutive sets (Sec. V-D) has the union's frames and the intersection's support. With a
  // smaller support, `contacts` must hold the stance too with every contact carrying at least its
  // f_z^min (6): the shared stance ends the path held by one set and starts the path held by the
  // other, and CBiRRT checks both endpoints with every contact of their set (a stance held by
  // one sole with the other set down on a 13.6 degree ramp was not held once that sole had to
  // carry its 10 N: "path: start is invalid").
  StanceResult solve(const std::vector<Contact>& contacts, const ComConfiguration& initial,
                     const ComConfiguration* reference = nullptr, const std::vector<Contact>* support = nullptr);

  const StanceOptions& options() const { return options_; }

 private:
  struct Levels;
  double contact_errors(const std::vector<Contact>& contacts, Eigen::VectorXd& e, Eigen::MatrixXd& J);
  double stability(const std::vector<Contact>& contacts, const ComConfiguration& y);
  Eigen::VectorXd stability_gradient(const std::vector<Contact>& contacts, const ComConfiguration& y, double eqp,
                                     const Eigen::MatrixXd& J0);
  // N_0' grad f at y from differences along a basis of null(J0); f evaluates what it needs.
  Eigen::VectorXd null_space_gradient(const std::function<double(const ComConfiguration&)>& f,
                                      const ComConfiguration& y, double f_y, const Eigen::MatrixXd& J0);
  Eigen::VectorXd distance_gradient(const CollisionDistance& pair, const ComConfiguration& y);
  bool robustness_enabled() const;
  bool robust_step(const ComConfiguration& y, const Eigen::MatrixXd& J0, Eigen::VectorXd& dy);
  double robust_e_qp(const ComConfiguration& y);  // e_qp of the tighter model (evaluates y)
  // The robustness pass: moves the stance `y` on while it stays one; returns the tighter e_qp.
  double make_robust(const std::vector<Contact>& contacts, ComConfiguration& y);
  // Whether y is a stance for `contacts` (frames, stability, limits, clearance; evaluates y).
  bool is_stance(const std::vector<Contact>& contacts, const ComConfiguration& y);
  double singularity_shortfall(const ComConfiguration& y) const;
  void evaluate(const ComConfiguration& y);
  ComConfiguration moved(const ComConfiguration& y, const Eigen::VectorXd& dy) const;
  double merit(const std::vector<Contact>& contacts, const ComConfiguration& y, const ComConfiguration* reference);
  bool polish(const std::vector<Contact>& contacts, ComConfiguration& y);
  // Pairs closer than collision_distance at the evaluated configuration (self and environment).
  std::vector<CollisionDistance> collisions();
  // Below this distance a pair counts in the merit and takes a row in its level (see merit()).
  double counted_clearance() const { return 0.75 * options_.collision_distance; }

  const Model& model_;
  StanceOptions options_;
  Data data_;
  ForceDistribution force_, robust_force_, loaded_force_;
  qp::Solver step_qp_;
  std::vector<int> frames_;
  std::vector<int> singular_;
  std::mt19937_64 rng_;
  CollisionChecker* collision_ = nullptr;
  std::vector<Contact> support_, robust_support_;
  std::vector<Contact> loaded_;  // the whole set, when the support is smaller (solve())
};

}  // namespace mc
