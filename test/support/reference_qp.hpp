// Reference QP solvers from Debian for tests and benchmarks: NLopt's SLSQP and Clp's
// quadratic simplex. Same problem form as mc::qp::Solver:
//   min 1/2 x'Hx + g'x  s.t.  A_eq x = b_eq,  A_in x <= b_in.
#pragma once

#include <Eigen/Core>

namespace mc::testing {

struct ReferenceResult {
  bool ok = false;
  double objective = 0;
  Eigen::VectorXd x;
};

ReferenceResult solve_with_slsqp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A_eq,
                                 const Eigen::VectorXd& b_eq, const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b_in);

// The baselines as a controller's user runs them on a QP that repeats each tick with new
// matrices and right-hand sides (the same sizes and H, g): the solver object built once, outside
// any timed loop, then solve() per tick. SLSQP: NLopt has no default stopping tolerance; it is
// given ftol_rel (and 1e-8 on each constraint). Clp: its default primal and dual tolerances
// (1e-7), the new coefficients set with modifyCoefficient. warm: from the previous tick's
// solution (SLSQP's x0) or basis (Clp); cold: from x = 0 or the all-slack basis.
class SlsqpQp {
 public:
  SlsqpQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, int n_eq, int n_in, double ftol_rel);
  ~SlsqpQp();
  ReferenceResult solve(const Eigen::MatrixXd& A_eq, const Eigen::VectorXd& b_eq, const Eigen::MatrixXd& A_in,
                        const Eigen::VectorXd& b_in, bool warm);

 private:
  struct Impl;
  Impl* impl_;
};

class ClpQp {
 public:
  ClpQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A_eq, const Eigen::MatrixXd& A_in);
  ~ClpQp();
  ReferenceResult solve(const Eigen::MatrixXd& A_eq, const Eigen::VectorXd& b_eq, const Eigen::MatrixXd& A_in,
                        const Eigen::VectorXd& b_in, bool warm);
  int warm_failures() const;  // warm solves that ended without an optimum and were solved again

 private:
  struct Impl;
  Impl* impl_;
};

ReferenceResult solve_with_clp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A_eq,
                               const Eigen::VectorXd& b_eq, const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b_in);

}  // namespace mc::testing
