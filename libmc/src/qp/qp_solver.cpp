// Goldfarb-Idnani dual active-set method. Notation of the paper: constraints n_i' x >= b_i
// (our A_in rows enter as n_i = -a_i, b_i = -b_in_i), J = L^-T Q with H = L L' and
// L^-1 N = Q [R; 0] for the active normals N. Then z = J2 J2' n_p is the primal step
// direction and r = R^-1 J1' n_p the change of the active multipliers per unit step.
#include "mc/qp/qp_solver.hpp"

#include <cmath>
#include <limits>

namespace mc::qp {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();

// The scale a row's violation is measured against: |a_i| (1 + |x|) + |b_i|. It scales with the
// row, so multiplying a row (a, b) by any factor does not change which points satisfy it.
double row_tolerance_scale(double row_norm, double b, double x_norm) {
  return row_norm * (1.0 + x_norm) + std::fabs(b);
}
}  // namespace

const char* to_string(Status s) {
  switch (s) {
    case Status::kOptimal: return "optimal";
    case Status::kInfeasible: return "infeasible";
    case Status::kNotPositiveDefinite: return "Hessian not positive definite";
    case Status::kIterationLimit: return "iteration limit";
    case Status::kInvalidInput: return "invalid input";
  }
  return "?";
}

Status Solver::fail(Status s, std::string message) {
  status_ = s;
  message_ = std::move(message);
  return s;
}

void Solver::resize(int n, int n_eq, int n_in) {
  if (n == n_ && n_eq == n_eq_ && n_in == n_in_) return;
  n_ = n, n_eq_ = n_eq, n_in_ = n_in;
  llt_ = Eigen::LLT<Eigen::MatrixXd>(n);
  J_.resize(n, n), R_.resize(n, n);
  x_.resize(n), tmp_.resize(n), inv_sqrt_diag_.resize(n), d_.resize(n), z_.resize(n), r_.resize(n), u_.resize(n),
      np_.resize(n);
  slack_.resize(n_in), row_scale_.resize(n_in), lambda_eq_.resize(n_eq), lambda_in_.resize(n_in);
  J_eq_.resize(n, n), R_eq_.resize(n, n), x_eq_.resize(n), u_eq_.resize(n);
  active_.reserve(n), active_in_.reserve(n), previous_active_in_.reserve(n), active_eq_.reserve(n);
  previous_active_in_.clear();
}

bool Solver::check_input(const MatrixRef& H, const VectorRef& g, const MatrixRef& A_eq, const VectorRef& b_eq,
                         const MatrixRef& A_in, const VectorRef& b_in) {
  const auto n = H.rows();
  if (H.cols() != n || g.size() != n || A_eq.cols() != n || A_in.cols() != n || b_eq.size() != A_eq.rows() ||
      b_in.size() != A_in.rows()) {
    fail(Status::kInvalidInput, "sizes do not match: H " + std::to_string(H.rows()) + "x" + std::to_string(H.cols()) +
                                    ", g " + std::to_string(g.size()) + ", A_eq " + std::to_string(A_eq.rows()) + "x" +
                                    std::to_string(A_eq.cols()) + ", b_eq " + std::to_string(b_eq.size()) + ", A_in " +
                                    std::to_string(A_in.rows()) + "x" + std::to_string(A_in.cols()) + ", b_in " +
                                    std::to_string(b_in.size()));
    return false;
  }
  return true;
}

bool Solver::check_values(const MatrixRef& H, const VectorRef& g, const MatrixRef& A_eq, const VectorRef& b_eq,
                          const MatrixRef& A_in, const VectorRef& b_in) {
  const auto n = H.rows();
  // A sum is finite when every term is (inf and NaN propagate); only a non-finite sum (which
  // may also be an overflow of huge finite values) needs the element-wise check. A_in enters
  // through its row norms (row_scale_, computed before), which propagate the same way.
  const double sum = H.sum() + g.sum() + A_eq.sum() + b_eq.sum() + row_scale_.sum() + b_in.sum();
  if (!std::isfinite(sum) && (!H.allFinite() || !g.allFinite() || !A_eq.allFinite() || !b_eq.allFinite() ||
                              !A_in.allFinite() || !b_in.allFinite())) {
    fail(Status::kInvalidInput, "a coefficient is not finite");
    return false;
  }
  // Only the symmetric part of H enters the objective; a non-symmetric H is a caller's error
  // (an upper triangle passed for the full matrix), never silently reinterpreted.
  if (diagonal_) return true;
  const double h_scale = H.cwiseAbs().maxCoeff();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = j + 1; i < n; ++i)
      if (std::fabs(H(i, j) - H(j, i)) > 1e-12 * h_scale) {
        fail(Status::kInvalidInput, "H is not symmetric: H(" + std::to_string(i) + "," + std::to_string(j) +
                                        ") = " + std::to_string(H(i, j)) + " but H(" + std::to_string(j) + "," +
                                        std::to_string(i) + ") = " + std::to_string(H(j, i)));
        return false;
      }
  return true;
}

void Solver::reset_to_unconstrained(const VectorRef& g) {
  // J = L^-T, x = -H^-1 g
  if (diagonal_) {
    J_.setZero();
    J_.diagonal() = inv_sqrt_diag_;
  } else {
    J_.setIdentity();
    llt_.matrixU().solveInPlace(J_);
  }
  tmp_.noalias() = J_.transpose() * g;
  x_.noalias() = J_ * tmp_;
  x_ = -x_;
  q_ = 0;
  active_.clear();
}

void Solver::directions(const Eigen::VectorXd& n) {
  d_.noalias() = J_.transpose() * n;
  z_.noalias() = J_.rightCols(n_ - q_) * d_.tail(n_ - q_);
  if (q_ > 0) {
    r_.head(q_) = d_.head(q_);
    R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solveInPlace(r_.head(q_));
  }
}

void Solver::rotate_columns(int a, int b, double c, double s) {
  // (J_a, J_b) <- (c J_a + s J_b, -s J_a + c J_b) in one pass over the rows (columns of a
  // force QP are 15 long: Eigen's expression set-up per call cost more than the arithmetic)
  double* ja = J_.col(a).data();
  double* jb = J_.col(b).data();
  for (int i = 0; i < n_; ++i) {
    const double x = ja[i], y = jb[i];
    ja[i] = c * x + s * y;
    jb[i] = -s * x + c * y;
  }
}

bool Solver::add_constraint() {
  // Rotate d so that d[q+1..n) = 0, applying the same rotations to the columns of J.
  for (int j = n_ - 1; j > q_; --j) {
    const double a = d_[j - 1], b = d_[j];
    if (b == 0) continue;
    const double h = std::sqrt(a * a + b * b), c = a / h, s = b / h;
    d_[j - 1] = h, d_[j] = 0;
    rotate_columns(j - 1, j, c, s);
  }
  if (std::fabs(d_[q_]) <= kEps * d_.head(q_ + 1).norm() * 10) return false;
  R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  ++q_;
  return true;
}

void Solver::drop_constraint(int l) {
  // Remove column l of R, then restore the triangle with rotations of rows (j, j+1).
  for (int k = l; k < q_ - 1; ++k) {
    R_.col(k).head(k + 2) = R_.col(k + 1).head(k + 2);
    u_[k] = u_[k + 1];
    active_[k] = active_[k + 1];
  }
  active_.pop_back();
  for (int j = l; j < q_ - 1; ++j) {
    const double a = R_(j, j), b = R_(j + 1, j);
    if (b == 0) continue;
    const double h = std::sqrt(a * a + b * b), c = a / h, s = b / h;
    for (int k = j; k < q_ - 1; ++k) {
      const double t1 = R_(j, k), t2 = R_(j + 1, k);
      R_(j, k) = c * t1 + s * t2;
      R_(j + 1, k) = -s * t1 + c * t2;
    }
    rotate_columns(j, j + 1, c, s);
  }
  --q_;
}

bool Solver::add_equalities(const MatrixRef& A_eq, const VectorRef& b_eq) {
  for (int i = 0; i < n_eq_; ++i) {
    np_ = A_eq.row(i).transpose();
    directions(np_);
    const double residual = np_.dot(x_) - b_eq[i];
    const double curvature = d_.tail(n_ - q_).squaredNorm();  // = z' n_p
    const double scale = row_tolerance_scale(np_.norm(), b_eq[i], x_.norm());
    if (curvature <= kEps * kEps * np_.squaredNorm() * 1e4) {
      // n_p lies in the span of the active normals: redundant if consistent, else contradictory.
      if (std::fabs(residual) <= options.feasibility_tolerance * scale) continue;
      fail(Status::kInfeasible, "equality " + std::to_string(i) + " contradicts the other equalities");
      return false;
    }
    const double t = -residual / curvature;
    x_ += t * z_;
    if (q_ > 0) u_.head(q_) -= t * r_.head(q_);
    u_[q_] = t;
    active_.push_back(-1 - i);
    if (!add_constraint()) {
      active_.pop_back();
      fail(Status::kInfeasible, "equality " + std::to_string(i) + " is linearly dependent");
      return false;
    }
  }
  return true;
}

bool Solver::try_warm_start(const MatrixRef& A_in, const VectorRef& b_in) {
  // Make the previous active inequalities equalities; keep the set if all their multipliers
  // come out non-negative (x is then optimal for this active set: an S-pair of the method).
  for (int i : previous_active_in_) {
    if (i >= n_in_) return false;
    np_ = -A_in.row(i).transpose();
    directions(np_);
    const double curvature = d_.tail(n_ - q_).squaredNorm();
    if (curvature <= kEps * kEps * np_.squaredNorm() * 1e4) continue;  // dependent: leave it out
    const double t = -(np_.dot(x_) + b_in[i]) / curvature;
    x_ += t * z_;
    if (q_ > 0) u_.head(q_) -= t * r_.head(q_);
    u_[q_] = t;
    active_.push_back(i);
    if (!add_constraint()) return false;
  }
  for (int k = 0; k < q_; ++k)
    if (active_[k] >= 0 && u_[k] < 0) return false;
  return true;
}

Status Solver::solve(const MatrixRef& H, const VectorRef& g, const MatrixRef& A_eq, const VectorRef& b_eq,
                     const MatrixRef& A_in, const VectorRef& b_in) {
  iterations_ = 0;
  message_.clear();
  if (!check_input(H, g, A_eq, b_eq, A_in, b_in)) return status_;
  resize(static_cast<int>(H.rows()), static_cast<int>(A_eq.rows()), static_cast<int>(A_in.rows()));
  // More equalities than variables are fine while they are consistent: the dependent ones are
  // recognised one by one in add_equalities().
  // Scale of each inequality row for the violation test, once per solve.
  row_scale_.noalias() = A_in.rowwise().norm();
  // A diagonal H (weighted least norm, as in force distribution) needs no factorization.
  diagonal_ = H.isDiagonal(0.0);
  if (!check_values(H, g, A_eq, b_eq, A_in, b_in)) return status_;
  if (diagonal_) {
    if (!(H.diagonal().minCoeff() > 1e-12 * H.diagonal().cwiseAbs().maxCoeff()))
      return fail(Status::kNotPositiveDefinite, "H is not positive definite (a diagonal entry is not positive)");
    inv_sqrt_diag_ = H.diagonal().cwiseSqrt().cwiseInverse();
  } else {
    llt_.compute(H);
    if (llt_.info() != Eigen::Success ||
        !(llt_.matrixLLT().diagonal().minCoeff() > 1e-12 * H.diagonal().cwiseAbs().maxCoeff()))
      return fail(Status::kNotPositiveDefinite, "H is not positive definite (Cholesky failed)");
  }

  reset_to_unconstrained(g);
  if (!add_equalities(A_eq, b_eq)) return status_;
  warm_started_ = false;
  if (options.warm_start && !previous_active_in_.empty()) {
    // the state after the equalities, to go back to when the old set does not fit this problem
    J_eq_ = J_, R_eq_ = R_, x_eq_ = x_, u_eq_ = u_;
    active_eq_ = active_;
    const int q_eq = q_;
    warm_started_ = try_warm_start(A_in, b_in);
    if (!warm_started_) {
      J_ = J_eq_, R_ = R_eq_, x_ = x_eq_, u_ = u_eq_;
      active_ = active_eq_;
      q_ = q_eq;
    }
  }

  const int max_iter = options.max_iterations > 0 ? options.max_iterations : 10 * (n_ + n_eq_ + n_in_) + 50;
  std::vector<char>& is_active = active_flags_;
  is_active.assign(static_cast<size_t>(n_in_), 0);
  for (int k = 0; k < q_; ++k)
    if (active_[k] >= 0) is_active[active_[k]] = 1;

  for (;;) {
    // Step 1: the most violated inactive inequality (violation scaled by its row).
    slack_ = b_in;
    slack_.noalias() -= A_in * x_;
    const double x_norm = x_.norm();
    int p = -1;
    double worst = 0;
    for (int i = 0; i < n_in_; ++i) {
      if (is_active[i]) continue;
      const double scale = row_tolerance_scale(row_scale_[i], b_in[i], x_norm);
      if (slack_[i] < -options.feasibility_tolerance * scale && slack_[i] / scale < worst)
        worst = slack_[i] / scale, p = i;
    }
    if (p < 0) break;  // primal feasible and dual feasible: optimal

    np_ = -A_in.row(p).transpose();
    double u_p = 0;
    for (;;) {
      if (++iterations_ > max_iter)
        return fail(Status::kIterationLimit, "no solution within " + std::to_string(max_iter) + " iterations");
      // Step 2a: directions.
      directions(np_);
      const double curvature = d_.tail(n_ - q_).squaredNorm();
      const bool no_primal_step = curvature <= kEps * kEps * np_.squaredNorm() * 1e4;
      // Step 2b: the longest dual-feasible step (t1) and the step that satisfies p (t2).
      double t1 = kInf;
      int l = -1;
      for (int k = 0; k < q_; ++k) {
        if (active_[k] >= 0 && r_[k] > 0) {
          const double t = u_[k] / r_[k];
          if (t < t1) t1 = t, l = k;
        }
      }
      const double violation = np_.dot(x_) + b_in[p];  // n_p' x - b_p, negative while violated
      const double t2 = no_primal_step ? kInf : -violation / curvature;
      const double t = std::min(t1, t2);
      if (t == kInf)
        return fail(Status::kInfeasible,
                    "inequality " + std::to_string(p) + " cannot be satisfied together with the active constraints");
      // Step 2c: take the step.
      if (!no_primal_step) x_ += t * z_;
      if (q_ > 0) u_.head(q_) -= t * r_.head(q_);
      u_p += t;
      if (t == t2) {  // full step: p becomes active
        u_[q_] = u_p;
        active_.push_back(p);
        if (!add_constraint()) {
          active_.pop_back();
          return fail(Status::kInfeasible, "inequality " + std::to_string(p) + " is degenerate");
        }
        is_active[p] = 1;
        break;
      }
      // partial step: constraint l leaves the active set, p is tried again
      is_active[active_[l]] = 0;
      drop_constraint(l);
    }
  }

  tmp_.noalias() = H * x_;
  objective_ = 0.5 * x_.dot(tmp_) + g.dot(x_);
  lambda_eq_.setZero(), lambda_in_.setZero();
  active_in_.clear();
  for (int k = 0; k < q_; ++k) {
    if (active_[k] < 0) {
      lambda_eq_[-1 - active_[k]] = -u_[k];
    } else {
      lambda_in_[active_[k]] = u_[k];
      active_in_.push_back(active_[k]);
    }
  }
  previous_active_in_ = active_in_;
  status_ = Status::kOptimal;
  return status_;
}

}  // namespace mc::qp
