#include "reference_qp.hpp"

#include <coin/ClpSimplex.hpp>
#include <coin/CoinPackedMatrix.hpp>
#include <nlopt.hpp>

#include <Eigen/Cholesky>

#include <vector>

namespace mc::testing {
namespace {

struct Problem {
  const Eigen::MatrixXd& H;
  const Eigen::VectorXd& g;
  const Eigen::MatrixXd& A_eq;
  const Eigen::VectorXd& b_eq;
  const Eigen::MatrixXd& A_in;
  const Eigen::VectorXd& b_in;
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  const auto& p = *static_cast<const Problem*>(data);
  Eigen::Map<const Eigen::VectorXd> xv(x, n);
  const Eigen::VectorXd Hx = p.H * xv;
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = Hx + p.g;
  return 0.5 * xv.dot(Hx) + p.g.dot(xv);
}

// c(x) = A x - b, row-major gradient m x n
template <bool kEquality>
void constraints(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
  const auto& p = *static_cast<const Problem*>(data);
  const Eigen::MatrixXd& A = kEquality ? p.A_eq : p.A_in;
  const Eigen::VectorXd& b = kEquality ? p.b_eq : p.b_in;
  Eigen::Map<const Eigen::VectorXd> xv(x, n);
  Eigen::Map<Eigen::VectorXd>(result, m) = A * xv - b;
  if (grad) Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(grad, m, n) = A;
}

ReferenceResult run_slsqp(const Problem& p, const Eigen::MatrixXd& H_orig, const Eigen::VectorXd& g_orig,
                          const Eigen::MatrixXd& to_x) {
  const auto n = static_cast<unsigned>(p.H.rows());
  nlopt::opt opt(nlopt::LD_SLSQP, n);
  opt.set_min_objective(objective, const_cast<Problem*>(&p));
  if (p.A_eq.rows() > 0)
    opt.add_equality_mconstraint(constraints<true>, const_cast<Problem*>(&p),
                                 std::vector<double>(static_cast<size_t>(p.A_eq.rows()), 1e-10));
  if (p.A_in.rows() > 0)
    opt.add_inequality_mconstraint(constraints<false>, const_cast<Problem*>(&p),
                                   std::vector<double>(static_cast<size_t>(p.A_in.rows()), 1e-10));
  opt.set_ftol_rel(1e-15);
  opt.set_xtol_rel(1e-13);
  opt.set_maxeval(20000);
  std::vector<double> y(n, 0.0);
  ReferenceResult r;
  try {
    double f = 0;
    r.ok = opt.optimize(y, f) > 0;
  } catch (const std::exception&) {
    r.ok = false;
  }
  r.x = to_x * Eigen::Map<Eigen::VectorXd>(y.data(), n);
  r.objective = 0.5 * r.x.dot(H_orig * r.x) + g_orig.dot(r.x);
  return r;
}

}  // namespace

struct SlsqpQp::Impl {
  Eigen::MatrixXd H, A_eq, A_in;
  Eigen::VectorXd g, b_eq, b_in;
  Problem problem{H, g, A_eq, b_eq, A_in, b_in};
  nlopt::opt opt;
  std::vector<double> x;
  Impl(const Eigen::MatrixXd& H_, const Eigen::VectorXd& g_, int n_eq, int n_in)
      : H(H_),
        A_eq(n_eq, H_.rows()),
        A_in(n_in, H_.rows()),
        g(g_),
        b_eq(n_eq),
        b_in(n_in),
        opt(nlopt::LD_SLSQP, static_cast<unsigned>(H_.rows())),
        x(static_cast<size_t>(H_.rows()), 0.0) {}
};

SlsqpQp::SlsqpQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, int n_eq, int n_in, double ftol_rel)
    : impl_(new Impl(H, g, n_eq, n_in)) {
  nlopt::opt& opt = impl_->opt;
  void* data = &impl_->problem;
  opt.set_min_objective(objective, data);
  // constraint tolerances: NLopt's default is 0; a force QP's rows are in N and N m
  if (n_eq > 0) opt.add_equality_mconstraint(constraints<true>, data, std::vector<double>(n_eq, 1e-8));
  if (n_in > 0) opt.add_inequality_mconstraint(constraints<false>, data, std::vector<double>(n_in, 1e-8));
  opt.set_ftol_rel(ftol_rel);
  opt.set_maxeval(1000);
}

SlsqpQp::~SlsqpQp() {
  delete impl_;
}

ReferenceResult SlsqpQp::solve(const Eigen::MatrixXd& A_eq, const Eigen::VectorXd& b_eq, const Eigen::MatrixXd& A_in,
                               const Eigen::VectorXd& b_in, bool warm) {
  impl_->A_eq = A_eq, impl_->b_eq = b_eq, impl_->A_in = A_in, impl_->b_in = b_in;
  if (!warm) std::fill(impl_->x.begin(), impl_->x.end(), 0.0);
  ReferenceResult r;
  double f = 0;
  try {
    r.ok = impl_->opt.optimize(impl_->x, f) > 0;
  } catch (const std::exception&) {
    r.ok = false;
  }
  r.x = Eigen::Map<const Eigen::VectorXd>(impl_->x.data(), static_cast<Eigen::Index>(impl_->x.size()));
  r.objective = 0.5 * r.x.dot(impl_->H * r.x) + impl_->g.dot(r.x);
  return r;
}

ReferenceResult solve_with_slsqp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A_eq,
                                 const Eigen::VectorXd& b_eq, const Eigen::MatrixXd& A_in,
                                 const Eigen::VectorXd& b_in) {
  // SLSQP models the Hessian by BFGS updates from the identity. In the coordinates y = L' x
  // (H = L L') the Hessian is the identity, so its model is exact from the first iteration;
  // in the original coordinates it stalls on about 7% of our random problems. From y = 0.
  const auto n = H.rows();
  const Eigen::LLT<Eigen::MatrixXd> llt(H);
  const Eigen::MatrixXd L_inv = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd gy = L_inv * g;
  const Eigen::MatrixXd A_eq_y = A_eq * L_inv.transpose(), A_in_y = A_in * L_inv.transpose();
  return run_slsqp(Problem{I, gy, A_eq_y, b_eq, A_in_y, b_in}, H, g, L_inv.transpose());
}

namespace {

// Loads min 1/2 x'Hx + g'x s.t. A_eq x = b_eq, A_in x <= b_in into `clp` (rows: equalities first).
void load_clp(ClpSimplex& clp, const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A_eq,
              const Eigen::VectorXd& b_eq, const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b_in) {
  const int n = static_cast<int>(H.rows());
  const int m = static_cast<int>(A_eq.rows() + A_in.rows());
  Eigen::MatrixXd A(m, n);
  A << A_eq, A_in;
  std::vector<double> row_lo(m), row_hi(m), col_lo(n, -COIN_DBL_MAX), col_hi(n, COIN_DBL_MAX);
  for (int i = 0; i < A_eq.rows(); ++i) row_lo[i] = row_hi[i] = b_eq[i];
  for (int i = 0; i < A_in.rows(); ++i) row_lo[A_eq.rows() + i] = -COIN_DBL_MAX, row_hi[A_eq.rows() + i] = b_in[i];
  CoinPackedMatrix matrix(true, 0, 0);  // column ordered
  matrix.setDimensions(m, 0);
  for (int j = 0; j < n; ++j) {
    std::vector<int> rows;
    std::vector<double> values;
    for (int i = 0; i < m; ++i)
      if (A(i, j) != 0) rows.push_back(i), values.push_back(A(i, j));
    matrix.appendCol(static_cast<int>(rows.size()), rows.data(), values.data());
  }
  clp.setLogLevel(0);
  clp.loadProblem(matrix, col_lo.data(), col_hi.data(), g.data(), row_lo.data(), row_hi.data());
  // Quadratic objective 1/2 x'Hx: Clp takes the lower triangle of H, column ordered.
  std::vector<CoinBigIndex> starts(n + 1, 0);
  std::vector<int> idx;
  std::vector<double> val;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i)
      if (H(i, j) != 0 && i >= j) idx.push_back(i), val.push_back(H(i, j));
    starts[j + 1] = static_cast<CoinBigIndex>(idx.size());
  }
  clp.loadQuadraticObjective(n, starts.data(), idx.data(), val.data());
  clp.scaling(0);  // Clp's automatic scaling stops its quadratic simplex early on force QPs
}

ReferenceResult clp_result(ClpSimplex& clp, const Eigen::MatrixXd& H, const Eigen::VectorXd& g) {
  ReferenceResult r;
  r.ok = clp.status() == 0;
  r.x = Eigen::Map<const Eigen::VectorXd>(clp.primalColumnSolution(), H.rows());
  r.objective = 0.5 * r.x.dot(H * r.x) + g.dot(r.x);
  return r;
}

}  // namespace

ReferenceResult solve_with_clp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A_eq,
                               const Eigen::VectorXd& b_eq, const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b_in) {
  ClpSimplex clp;
  load_clp(clp, H, g, A_eq, b_eq, A_in, b_in);
  clp.primal();
  return clp_result(clp, H, g);
}

struct ClpQp::Impl {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  ClpSimplex clp;
  int warm_failures = 0;
};

ClpQp::ClpQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A_eq,
             const Eigen::MatrixXd& A_in)
    : impl_(new Impl{H, g, {}}) {
  load_clp(impl_->clp, H, g, A_eq, Eigen::VectorXd::Zero(A_eq.rows()), A_in, Eigen::VectorXd::Zero(A_in.rows()));
}

ClpQp::~ClpQp() {
  delete impl_;
}

int ClpQp::warm_failures() const {
  return impl_->warm_failures;
}

ReferenceResult ClpQp::solve(const Eigen::MatrixXd& A_eq, const Eigen::VectorXd& b_eq, const Eigen::MatrixXd& A_in,
                             const Eigen::VectorXd& b_in, bool warm) {
  ClpSimplex& clp = impl_->clp;
  const int n_eq = static_cast<int>(A_eq.rows());
  for (int j = 0; j < A_eq.cols(); ++j) {
    for (int i = 0; i < n_eq; ++i) clp.modifyCoefficient(i, j, A_eq(i, j));
    for (int i = 0; i < A_in.rows(); ++i) clp.modifyCoefficient(n_eq + i, j, A_in(i, j));
  }
  for (int i = 0; i < n_eq; ++i) clp.setRowBounds(i, b_eq[i], b_eq[i]);
  for (int i = 0; i < A_in.rows(); ++i) clp.setRowBounds(n_eq + i, -COIN_DBL_MAX, b_in[i]);
  if (!warm) clp.allSlackBasis(true);
  clp.primal();  // from the current basis: the previous tick's, or all slack
  // From the previous basis, Clp's quadratic primal sometimes ends without an optimum after the
  // coefficients changed (status 1-3): as a careful user would, solve again from all slack and,
  // should that fail too, from the tick's problem loaded afresh (counted in the time).
  if (warm && clp.status() != 0) {
    ++impl_->warm_failures;
    clp.allSlackBasis(true);
    clp.primal();
    if (clp.status() != 0) {
      clp = ClpSimplex();
      load_clp(clp, impl_->H, impl_->g, A_eq, b_eq, A_in, b_in);
      clp.primal();
    }
  }
  return clp_result(clp, impl_->H, impl_->g);
}

}  // namespace mc::testing
