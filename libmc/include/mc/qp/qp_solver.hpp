// A dense, strictly convex quadratic program solver: the dual active-set method of Goldfarb
// and Idnani (Math. Programming 27, 1983), on Eigen.
//
//   minimize    1/2 x' H x + g' x
//   subject to  A_eq x  = b_eq
//               A_in x <= b_in
//
// H must be symmetric positive definite (a non-symmetric H is refused as kInvalidInput). Each
// constraint's violation is measured relative to its row's scale |a_i| (1 + |x|) + |b_i|, so
// rows of any magnitude are treated alike; consistent redundant equalities (even more of them
// than variables) are accepted, contradictory ones reported. The method starts from the unconstrained minimum
// and adds violated constraints one at a time while keeping the dual iterate feasible, so
// infeasibility is detected (no step can reduce a violation) rather than iterated on.
// Workspace is allocated for the problem sizes of the first call and reused while they stay
// the same: repeated solves of a controller's QP do not allocate.
//
// Warm start: with warm_start enabled, the active set of the previous solve is tried first.
// It is accepted only when it yields a dual-feasible point; the answer is the same as a cold
// solve's, typically in fewer iterations.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <string>
#include <vector>

namespace mc::qp {

enum class Status {
  kOptimal,
  kInfeasible,           // the constraints have no common point (or equalities contradict)
  kNotPositiveDefinite,  // H is not (numerically) symmetric positive definite
  kIterationLimit,
  kInvalidInput,  // sizes do not match, a number is not finite, or H is not symmetric
};
const char* to_string(Status s);

struct Options {
  int max_iterations = 0;               // 0: 10 * (n + number of constraints) + 50
  double feasibility_tolerance = 1e-9;  // constraint violation accepted, relative to the row's scale
  bool warm_start = false;
};

class Solver {
 public:
  using MatrixRef = Eigen::Ref<const Eigen::MatrixXd>;
  using VectorRef = Eigen::Ref<const Eigen::VectorXd>;

  Options options;

  Status solve(const MatrixRef& H, const VectorRef& g, const MatrixRef& A_eq, const VectorRef& b_eq,
               const MatrixRef& A_in, const VectorRef& b_in);

  // After kOptimal: the minimizer, the objective, and multipliers such that
  //   H x + g + A_eq' lambda_eq + A_in' lambda_in = 0,  lambda_in >= 0.
  const Eigen::VectorXd& x() const { return x_; }
  double objective() const { return objective_; }
  const Eigen::VectorXd& lambda_eq() const { return lambda_eq_; }
  const Eigen::VectorXd& lambda_in() const { return lambda_in_; }
  // Indices of the inequality rows active at the solution.
  const std::vector<int>& active_inequalities() const { return active_in_; }
  int iterations() const { return iterations_; }
  // Forgets the previous active set: the next solve starts cold, as the first one did.
  void reset_warm_start() { previous_active_in_.clear(); }
  // Whether the last solve started from the previous active set (the warm start was accepted).
  bool warm_started() const { return warm_started_; }
  Status status() const { return status_; }
  // Why the last solve did not succeed, naming the constraint where possible.
  const std::string& message() const { return message_; }

 private:
  void resize(int n, int n_eq, int n_in);
  bool check_input(const MatrixRef& H, const VectorRef& g, const MatrixRef& A_eq, const VectorRef& b_eq,
                   const MatrixRef& A_in, const VectorRef& b_in);
  bool check_values(const MatrixRef& H, const VectorRef& g, const MatrixRef& A_eq, const VectorRef& b_eq,
                    const MatrixRef& A_in, const VectorRef& b_in);
  void reset_to_unconstrained(const VectorRef& g);
  // Step directions for adding the constraint with normal n: d = J' n, z = J2 d2, r = R^-1 d1.
  void directions(const Eigen::VectorXd& n);
  bool add_constraint();  // with the current d; false when linearly dependent
  void rotate_columns(int a, int b, double c, double s);
  void drop_constraint(int position);
  bool add_equalities(const MatrixRef& A_eq, const VectorRef& b_eq);
  bool try_warm_start(const MatrixRef& A_in, const VectorRef& b_in);
  Status fail(Status s, std::string message);

  int n_ = -1, n_eq_ = -1, n_in_ = -1;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::MatrixXd J_, R_;
  bool diagonal_ = false;
  Eigen::VectorXd inv_sqrt_diag_;
  Eigen::VectorXd x_, tmp_, d_, z_, r_, u_, np_, slack_, row_scale_, lambda_eq_, lambda_in_;
  std::vector<int> active_;  // active constraints: equalities as -1 - i, inequalities as i
  std::vector<int> active_in_, previous_active_in_;
  std::vector<char> active_flags_;
  Eigen::MatrixXd J_eq_, R_eq_;  // the factorization after the equalities (warm start's fallback)
  Eigen::VectorXd x_eq_, u_eq_;
  std::vector<int> active_eq_;
  bool warm_started_ = false;
  int q_ = 0;
  double objective_ = 0;
  int iterations_ = 0;
  Status status_ = Status::kInvalidInput;
  std::string message_;
};

}  // namespace mc::qp
