// The QP solver against NLopt SLSQP and Clp on random feasible problems, plus KKT
// certificates, degenerate and redundant constraints, infeasibility and warm starts.
#include <gtest/gtest.h>

#include <random>

#include "mc/qp/qp_solver.hpp"
#include "reference_qp.hpp"

namespace mc {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Problem {
  MatrixXd H, A_eq, A_in;
  VectorXd g, b_eq, b_in, x_feasible;
};

// A strictly convex QP with a known feasible point; about a third of the inequalities are
// tight at that point, so solutions often sit on degenerate vertices.
Problem random_problem(std::mt19937_64& rng, int n, int n_eq, int n_in) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto randn = [&](int r, int c) { return MatrixXd(MatrixXd::NullaryExpr(r, c, [&] { return N(rng); })); };
  Problem p;
  const MatrixXd M = randn(n, n);
  p.H = M.transpose() * M + 0.1 * MatrixXd::Identity(n, n);
  p.g = randn(n, 1) * 5;
  p.x_feasible = randn(n, 1);
  p.A_eq = randn(n_eq, n);
  p.b_eq = p.A_eq * p.x_feasible;
  p.A_in = randn(n_in, n);
  p.b_in = p.A_in * p.x_feasible;
  for (int i = 0; i < n_in; ++i) p.b_in[i] += U(rng) < 0.33 ? 0.0 : U(rng);
  return p;
}

// KKT conditions of the solver's answer, from the problem data alone.
void expect_kkt(const Problem& p, const qp::Solver& s, double tol) {
  const VectorXd& x = s.x();
  const double scale = 1.0 + p.g.norm() + p.H.norm() * x.norm();
  const VectorXd stationarity = p.H * x + p.g + p.A_eq.transpose() * s.lambda_eq() + p.A_in.transpose() * s.lambda_in();
  EXPECT_LT(stationarity.norm(), tol * scale);
  if (p.A_eq.rows()) {
    EXPECT_LT((p.A_eq * x - p.b_eq).cwiseAbs().maxCoeff(), tol * (1 + x.norm()));
  }
  if (p.A_in.rows()) {
    const VectorXd slack = p.b_in - p.A_in * x;
    EXPECT_GT(slack.minCoeff(), -tol * (1 + x.norm()));
    EXPECT_GE(s.lambda_in().minCoeff(), 0.0);
    EXPECT_LT(slack.cwiseProduct(s.lambda_in()).cwiseAbs().maxCoeff(), tol * scale);
  }
}

TEST(Qp, ThousandRandomProblemsMatchSlsqp) {
  std::mt19937_64 rng(2024);
  qp::Solver solver;
  int compared = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const int n = 5 + static_cast<int>(rng() % 56);
    const int n_eq = static_cast<int>(rng() % (n / 3 + 1));
    const int n_in = static_cast<int>(rng() % (2 * n + 1));
    const Problem p = random_problem(rng, n, n_eq, n_in);
    ASSERT_EQ(solver.solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in), qp::Status::kOptimal)
        << "trial " << trial << ": " << solver.message();
    expect_kkt(p, solver, 1e-8);
    const auto ref = testing::solve_with_slsqp(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in);
    ASSERT_TRUE(ref.ok) << "SLSQP failed on trial " << trial;
    ASSERT_NEAR(solver.objective(), ref.objective, 1e-7 * std::max(1.0, std::fabs(ref.objective)))
        << "trial " << trial << " n=" << n << " eq=" << n_eq << " in=" << n_in;
    ++compared;
  }
  EXPECT_EQ(compared, 1000);
}

TEST(Qp, RandomProblemsMatchClp) {
  std::mt19937_64 rng(7);
  qp::Solver solver;
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 5 + static_cast<int>(rng() % 36);
    const Problem p = random_problem(rng, n, static_cast<int>(rng() % (n / 3 + 1)), static_cast<int>(rng() % (2 * n)));
    ASSERT_EQ(solver.solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in), qp::Status::kOptimal);
    const auto ref = testing::solve_with_clp(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in);
    ASSERT_TRUE(ref.ok) << "Clp failed on trial " << trial;
    EXPECT_NEAR(solver.objective(), ref.objective, 1e-7 * std::max(1.0, std::fabs(ref.objective))) << trial;
  }
}

TEST(Qp, UnconstrainedAndBoxProblemsHaveTheirClosedForm) {
  qp::Solver s;
  const MatrixXd H = MatrixXd::Identity(3, 3) * 2;
  const VectorXd g = VectorXd::Constant(3, -4);  // minimum at x = 2
  const MatrixXd none(0, 3);
  const VectorXd empty(0);
  ASSERT_EQ(s.solve(H, g, none, empty, none, empty), qp::Status::kOptimal);
  EXPECT_LT((s.x() - VectorXd::Constant(3, 2)).norm(), 1e-14);
  // x <= 1: the bound is active with multiplier 2 (H x + g + lambda = 0 at x = 1).
  ASSERT_EQ(s.solve(H, g, none, empty, MatrixXd::Identity(3, 3), VectorXd::Ones(3)), qp::Status::kOptimal);
  EXPECT_LT((s.x() - VectorXd::Ones(3)).norm(), 1e-14);
  EXPECT_LT((s.lambda_in() - VectorXd::Constant(3, 2)).norm(), 1e-13);
  EXPECT_EQ(s.active_inequalities().size(), 3u);
}

TEST(Qp, RedundantAndDegenerateConstraints) {
  std::mt19937_64 rng(11);
  qp::Solver s;
  for (int trial = 0; trial < 100; ++trial) {
    Problem p = random_problem(rng, 10, 3, 12);
    // Duplicate an equality, duplicate an inequality, add a scaled copy, and many rows
    // through the same vertex (more tight constraints at x_feasible than variables).
    MatrixXd A_eq(4, 10);
    A_eq << p.A_eq, p.A_eq.row(0) * 2.0;
    VectorXd b_eq(4);
    b_eq << p.b_eq, p.b_eq[0] * 2.0;
    const MatrixXd extra = MatrixXd::Random(15, 10);
    MatrixXd A_in(12 + 2 + 15, 10);
    A_in << p.A_in, p.A_in.row(1), p.A_in.row(2) * 3.0, extra;
    VectorXd b_in(A_in.rows());
    b_in << p.b_in, p.b_in[1], p.b_in[2] * 3.0, extra * p.x_feasible;
    Problem q{p.H, A_eq, A_in, p.g, b_eq, b_in, p.x_feasible};
    ASSERT_EQ(s.solve(q.H, q.g, q.A_eq, q.b_eq, q.A_in, q.b_in), qp::Status::kOptimal) << trial << s.message();
    expect_kkt(q, s, 1e-8);
    const auto ref = testing::solve_with_slsqp(q.H, q.g, q.A_eq, q.b_eq, q.A_in, q.b_in);
    if (ref.ok) {
      EXPECT_NEAR(s.objective(), ref.objective, 1e-7 * std::max(1.0, std::fabs(ref.objective)));
    }
    // The duplicate equality must not disturb the multipliers' consistency.
    EXPECT_LT((q.A_eq * s.x() - q.b_eq).norm(), 1e-9);
  }
}

TEST(Qp, InfeasibleProblemsAreReported) {
  qp::Solver s;
  const MatrixXd H = MatrixXd::Identity(2, 2);
  const VectorXd g = VectorXd::Zero(2);
  const MatrixXd none(0, 2);
  const VectorXd empty(0);
  // x0 <= -1 and -x0 <= -1 (x0 >= 1)
  MatrixXd A(2, 2);
  A << 1, 0, -1, 0;
  EXPECT_EQ(s.solve(H, g, none, empty, A, VectorXd::Constant(2, -1)), qp::Status::kInfeasible);
  EXPECT_FALSE(s.message().empty());
  // contradictory equalities: x0 + x1 = 1, 2 x0 + 2 x1 = 3
  MatrixXd E(2, 2);
  E << 1, 1, 2, 2;
  VectorXd e(2);
  e << 1, 3;
  EXPECT_EQ(s.solve(H, g, E, e, none, empty), qp::Status::kInfeasible);
  // equality x0 = 2 against x0 <= 1
  MatrixXd E1(1, 2), A1(1, 2);
  E1 << 1, 0;
  A1 << 1, 0;
  EXPECT_EQ(s.solve(H, g, E1, VectorXd::Constant(1, 2), A1, VectorXd::Constant(1, 1)), qp::Status::kInfeasible);
  // random infeasible: a feasible problem plus the negation of a tight constraint shifted by 1
  std::mt19937_64 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    Problem p = random_problem(rng, 8, 2, 10);
    MatrixXd A_in(11, 8);
    A_in << p.A_in, -p.A_in.row(0);
    VectorXd b_in(11);
    b_in << p.b_in, -p.b_in[0] - 1.0;  // a0 x <= b0 and a0 x >= b0 + 1
    EXPECT_EQ(s.solve(p.H, p.g, p.A_eq, p.b_eq, A_in, b_in), qp::Status::kInfeasible) << trial;
  }
}

TEST(Qp, BadHessianAndBadInput) {
  qp::Solver s;
  MatrixXd H(2, 2);
  H << 1, 0, 0, -1;
  const MatrixXd none(0, 2);
  const VectorXd empty(0);
  EXPECT_EQ(s.solve(H, VectorXd::Zero(2), none, empty, none, empty), qp::Status::kNotPositiveDefinite);
  H(1, 1) = 0;
  EXPECT_EQ(s.solve(H, VectorXd::Zero(2), none, empty, none, empty), qp::Status::kNotPositiveDefinite);
  EXPECT_EQ(s.solve(MatrixXd::Identity(2, 2), VectorXd::Zero(3), none, empty, none, empty), qp::Status::kInvalidInput);
  VectorXd g = VectorXd::Zero(2);
  g[1] = std::nan("");
  EXPECT_EQ(s.solve(MatrixXd::Identity(2, 2), g, none, empty, none, empty), qp::Status::kInvalidInput);
  EXPECT_NE(s.message().find("not finite"), std::string::npos);
}

// Three consistent equalities in two variables: x0 = 1, x1 = 2, x0 + x1 = 3 has one point.
TEST(Qp, MoreConsistentEqualitiesThanVariables) {
  qp::Solver s;
  MatrixXd E(3, 2);
  E << 1, 0, 0, 1, 1, 1;
  VectorXd e(3);
  e << 1, 2, 3;
  const MatrixXd none(0, 2);
  const VectorXd empty(0);
  ASSERT_EQ(s.solve(MatrixXd::Identity(2, 2), VectorXd::Zero(2), E, e, none, empty), qp::Status::kOptimal)
      << s.message();
  EXPECT_LT((s.x() - Eigen::Vector2d(1, 2)).norm(), 1e-14);
  // ... and with the third contradicting the others by 1e-3: infeasible
  e[2] = 3.001;
  EXPECT_EQ(s.solve(MatrixXd::Identity(2, 2), VectorXd::Zero(2), E, e, none, empty), qp::Status::kInfeasible);
}

// Only a symmetric H is a QP's Hessian: an upper triangle passed for the whole matrix is refused.
TEST(Qp, NonSymmetricHessianIsRefused) {
  qp::Solver s;
  MatrixXd H(2, 2);
  H << 2, 5, 0, 2;
  const MatrixXd none(0, 2);
  const VectorXd empty(0);
  EXPECT_EQ(s.solve(H, VectorXd::Ones(2), none, empty, none, empty), qp::Status::kInvalidInput);
  EXPECT_NE(s.message().find("not symmetric"), std::string::npos) << s.message();
  H(1, 0) = 5 * (1 + 1e-15);  // symmetric to rounding: accepted
  EXPECT_EQ(s.solve(H + MatrixXd::Identity(2, 2) * 4, VectorXd::Ones(2), none, empty, none, empty),
            qp::Status::kOptimal);
}

// Scaling a constraint row (a, b) by any factor describes the same set: the answer must not
// change. Rows scaled by 1e-8 were once held to an absolute tolerance (off by 3.5e-3).
TEST(Qp, ToleranceIsRelativeToEachRowsScale) {
  std::mt19937_64 rng(21);
  qp::Solver s;
  for (int trial = 0; trial < 50; ++trial) {
    Problem p = random_problem(rng, 8, 2, 16);
    ASSERT_EQ(s.solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in), qp::Status::kOptimal);
    const VectorXd x = s.x();
    for (double factor : {1e-8, 1e-4, 1e4, 1e8}) {
      const MatrixXd A_eq = p.A_eq * factor, A_in = p.A_in * factor;
      const VectorXd b_eq = p.b_eq * factor, b_in = p.b_in * factor;
      ASSERT_EQ(s.solve(p.H, p.g, A_eq, b_eq, A_in, b_in), qp::Status::kOptimal) << trial << " x" << factor;
      EXPECT_LT((s.x() - x).norm(), 1e-7 * (1 + x.norm())) << trial << " rows x" << factor;
    }
  }
}

TEST(Qp, IterationLimit) {
  std::mt19937_64 rng(5);
  const Problem p = random_problem(rng, 30, 0, 60);
  qp::Solver s;
  ASSERT_EQ(s.solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in), qp::Status::kOptimal);
  ASSERT_GT(s.iterations(), 2);
  s.options.max_iterations = 2;
  EXPECT_EQ(s.solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in), qp::Status::kIterationLimit);
}

// A controller's sequence of slowly changing problems: warm starts give the same answers.
TEST(Qp, WarmStartGivesTheSameAnswer) {
  std::mt19937_64 rng(9);
  Problem p = random_problem(rng, 20, 4, 40);
  qp::Solver cold, warm;
  warm.options.warm_start = true;
  int cold_iterations = 0, warm_iterations = 0;
  for (int step = 0; step < 200; ++step) {
    p.g += 0.01 * VectorXd::Random(20);
    if (step % 50 == 49) p.g = VectorXd::Random(20) * 5;  // a jump: the old set does not fit
    ASSERT_EQ(cold.solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in), qp::Status::kOptimal);
    ASSERT_EQ(warm.solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in), qp::Status::kOptimal);
    ASSERT_LT((cold.x() - warm.x()).norm(), 1e-9 * (1 + cold.x().norm())) << step;
    cold_iterations += cold.iterations();
    warm_iterations += warm.iterations();
  }
  EXPECT_LT(warm_iterations, cold_iterations);
}

}  // namespace
}  // namespace mc
