// The force-distribution QP of two feet and one hand on TORO (eqs. 17, 25, 26) as a controller
// meets it: 64 ticks of a swaying robot (every joint a few hundredths of a radian off its stance,
// so the contact Jacobians, the equality matrix and the torque rows change every tick) with a new
// required wrench w (gravity plus a CoM compliance force) each tick, cycled. Solved by our
// Goldfarb-Idnani solver, by NLopt SLSQP and by Clp, each set up once outside the timed loop as
// its users would, warm-started from the previous tick where the library supports it (and cold,
// for reference). SLSQP's tolerance is the loosest that reaches our optimum on every tick; Clp
// keeps its default tolerances. A baseline must reach our optimum on every tick, or its time
// means nothing. Also our solver on random dense QPs by size.
#include <benchmark/benchmark.h>

#include <random>

#include "mc/force/force_distribution.hpp"
#include "mc/model/kinematics.hpp"
#include "mc/model/urdf_loader.hpp"
#include "reference_qp.hpp"

namespace {

constexpr int kTicks = 64;

struct Ticks {
  std::vector<mc::ForceDistribution::Qp> qp;  // per tick
  std::vector<Eigen::VectorXd> optimum_F;     // ours, per tick (cold)
  std::vector<double> optimum;                // objective per tick
  int n_eq = 0, n_in = 0;
  Ticks() {
    const mc::Model model = mc::load_urdf_file(std::string(MC_CONFIG_DIR) + "/robots/toro/toro.urdf");
    mc::Data data(model);
    std::vector<mc::Contact> contacts;
    for (const char* sole : {"l_sole", "r_sole"}) {
      mc::Contact k;
      k.end_effector = sole, k.friction = 0.7, k.torsional_friction = 0.02, k.min_normal_force = 10;
      contacts.push_back(k);
    }
    mc::Contact hand;
    hand.end_effector = "l_grasp", hand.type = mc::Contact::Type::kBilateral;
    contacts.push_back(hand);
    mc::ForceDistribution fd;
    fd.options.warm_start = false;
    std::mt19937_64 rng(7);
    std::normal_distribution<double> n(0, 1);
    std::vector<double> phase(static_cast<size_t>(model.nq()));
    for (auto& p : phase) p = 2 * M_PI * std::uniform_real_distribution<double>(0, 1)(rng);
    for (int t = 0; t < kTicks; ++t) {
      mc::Configuration c = mc::Configuration::neutral(model);
      for (int j = 0; j < model.nq(); ++j) c.q[j] = 0.03 * std::sin(2 * M_PI * t / kTicks + phase[j]);
      mc::forward_kinematics(model, data, c);
      c.base_position.z() = -mc::frame_pose(model, data, model.frame("l_sole")).p.z();
      mc::forward_kinematics(model, data, c);
      mc::com_jacobian(model, data);
      fd.set_contacts(model, data, contacts);
      // w = m g0 - F_c with F_c of a CoM 1-2 cm off and a hip a few degrees off: up to 40 N, 10 N m
      mc::Vec6 w = mc::Vec6::Zero();
      w.head<3>() = -model.total_mass * model.gravity;
      for (int i = 0; i < 3; ++i) w[i] += 20 * n(rng), w[3 + i] += 5 * n(rng);
      const auto& r = fd.solve(w);
      if (r.status != mc::ForceDistributionResult::Status::kExact) throw std::runtime_error("tick QP not exact");
      qp.push_back(fd.last_qp());
      Eigen::VectorXd F(qp.back().H.rows());
      int row = 0;
      for (const auto& x : r.wrenches) F.segment(row, x.size()) = x, row += static_cast<int>(x.size());
      optimum_F.push_back(F);
      optimum.push_back(0.5 * F.dot(qp.back().H * F) + qp.back().g.dot(F));
    }
    n_eq = static_cast<int>(qp[0].A_eq.rows()), n_in = static_cast<int>(qp[0].A_in.rows());
  }
  // A baseline's answer is our optimum: objective within 1e-6 relative, constraints within 1e-6.
  bool same_optimum(int t, const mc::testing::ReferenceResult& r) const {
    if (!r.ok) return false;
    const auto& p = qp[t];
    const double violation =
        std::max((p.A_eq * r.x - p.b_eq).cwiseAbs().maxCoeff(), (p.A_in * r.x - p.b_in).maxCoeff());
    return std::fabs(r.objective - optimum[t]) <= 1e-6 * (1 + std::fabs(optimum[t])) &&
           violation <= 1e-6 * (1 + p.b_eq.norm());
  }
};

const Ticks& ticks() {
  static const Ticks t;
  return t;
}

void our_qp(benchmark::State& state, bool warm) {
  const Ticks& s = ticks();
  mc::qp::Solver solver;
  solver.options.warm_start = warm;
  for (int t = 0; t < kTicks; ++t) {  // the force distribution's optimum, warm or cold
    const auto& p = s.qp[t];
    solver.solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in);
    if ((solver.x() - s.optimum_F[t]).norm() > 1e-9 * (1 + s.optimum_F[t].norm()))
      return state.SkipWithError("our QP did not reproduce the force distribution's optimum");
  }
  int t = 0, iterations = 0, solves = 0, warm_starts = 0;
  for (auto _ : state) {
    const auto& p = s.qp[t++ % kTicks];
    benchmark::DoNotOptimize(solver.solve(p.H, p.g, p.A_eq, p.b_eq, p.A_in, p.b_in));
    iterations += solver.iterations(), ++solves, warm_starts += solver.warm_started();
  }
  state.counters["count_warm_started"] = static_cast<double>(warm_starts) / solves;
  state.counters["count_iterations"] = static_cast<double>(iterations) / solves;
  state.counters["count_variables"] = static_cast<double>(s.qp[0].H.rows());
  state.counters["count_inequalities"] = static_cast<double>(s.n_in);
}

// The loosest ftol_rel at which SLSQP reaches our optimum on every tick, warm and cold.
double slsqp_tolerance(const Ticks& s) {
  for (double ftol : {1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-14}) {
    bool all = true;
    for (bool warm : {false, true}) {
      mc::testing::SlsqpQp slsqp(s.qp[0].H, s.qp[0].g, s.n_eq, s.n_in, ftol);
      for (int t = 0; t < kTicks && all; ++t) {
        const auto& p = s.qp[t];
        all = s.same_optimum(t, slsqp.solve(p.A_eq, p.b_eq, p.A_in, p.b_in, warm));
      }
    }
    if (all) return ftol;
  }
  return 0;
}

void slsqp_qp(benchmark::State& state, bool warm) {
  const Ticks& s = ticks();
  static const double ftol = slsqp_tolerance(s);
  if (ftol == 0) return state.SkipWithError("SLSQP does not reach our optimum at any tolerance");
  mc::testing::SlsqpQp slsqp(s.qp[0].H, s.qp[0].g, s.n_eq, s.n_in, ftol);
  int t = 0;
  for (auto _ : state) {
    const auto& p = s.qp[t % kTicks];
    const auto r = slsqp.solve(p.A_eq, p.b_eq, p.A_in, p.b_in, warm);
    if (!s.same_optimum(t % kTicks, r)) return state.SkipWithError("SLSQP missed our optimum");
    ++t;
    benchmark::DoNotOptimize(r.objective);
  }
  state.counters["count_ftol_rel"] = ftol;
}

// Clp's quadratic simplex misses the optimum of some ticks even from a fresh model (tick 37 of 64
// here): those are counted (count_missed, the share of solves) and their time is kept; more than
// one in ten misses and the figure is withdrawn.
void clp_qp(benchmark::State& state, bool warm) {
  const Ticks& s = ticks();
  mc::testing::ClpQp clp(s.qp[0].H, s.qp[0].g, s.qp[0].A_eq, s.qp[0].A_in);
  int t = 0, missed = 0;
  for (auto _ : state) {
    const auto& p = s.qp[t % kTicks];
    const auto r = clp.solve(p.A_eq, p.b_eq, p.A_in, p.b_in, warm);
    missed += !s.same_optimum(t % kTicks, r);
    ++t;
    benchmark::DoNotOptimize(r.objective);
  }
  if (missed * 10 > t) return state.SkipWithError("Clp missed our optimum on more than a tenth of the ticks");
  state.counters["count_missed"] = static_cast<double>(missed) / std::max(1, t);
  state.counters["count_warm_failures"] = static_cast<double>(clp.warm_failures()) / std::max(1, t);
}

// The goal's figure: the force QP of a tick, warm-started, as the controller runs it.
void force_qp_2feet_1hand(benchmark::State& state) {
  our_qp(state, true);
}
void force_qp_2feet_1hand__nlopt_slsqp(benchmark::State& state) {
  slsqp_qp(state, true);
}
void force_qp_2feet_1hand__clp(benchmark::State& state) {
  clp_qp(state, true);
}
// the warm start's effect on our solver: the same ticks from a cold start
void force_qp_2feet_1hand__our_cold_start(benchmark::State& state) {
  our_qp(state, false);
}
void force_qp_2feet_1hand_cold(benchmark::State& state) {
  our_qp(state, false);
}
void force_qp_2feet_1hand_cold__nlopt_slsqp(benchmark::State& state) {
  slsqp_qp(state, false);
}
void force_qp_2feet_1hand_cold__clp(benchmark::State& state) {
  clp_qp(state, false);
}

void qp_dense(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::mt19937_64 rng(n);
  std::normal_distribution<double> N(0, 1);
  auto randn = [&](int r, int c) {
    return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(r, c, [&] { return N(rng); }));
  };
  struct P {
    Eigen::MatrixXd H, Ae, Ai;
    Eigen::VectorXd g, be, bi;
  };
  std::vector<P> problems;
  for (int k = 0; k < 16; ++k) {
    P p;
    const Eigen::MatrixXd M = randn(n, n);
    p.H = M.transpose() * M + 0.1 * Eigen::MatrixXd::Identity(n, n);
    p.g = randn(n, 1) * 5;
    const Eigen::VectorXd x0 = randn(n, 1);
    p.Ae = randn(n / 4, n), p.be = p.Ae * x0;
    p.Ai = randn(2 * n, n), p.bi = p.Ai * x0 + Eigen::VectorXd::Ones(2 * n) * 0.5;
    problems.push_back(p);
  }
  mc::qp::Solver solver;
  size_t i = 0;
  for (auto _ : state) {
    const P& p = problems[i++ % problems.size()];
    benchmark::DoNotOptimize(solver.solve(p.H, p.g, p.Ae, p.be, p.Ai, p.bi));
  }
}

BENCHMARK(force_qp_2feet_1hand)->Unit(benchmark::kMicrosecond);
BENCHMARK(force_qp_2feet_1hand__nlopt_slsqp)->Unit(benchmark::kMicrosecond);
BENCHMARK(force_qp_2feet_1hand__clp)->Unit(benchmark::kMicrosecond);
BENCHMARK(force_qp_2feet_1hand__our_cold_start)->Unit(benchmark::kMicrosecond);
BENCHMARK(force_qp_2feet_1hand_cold)->Unit(benchmark::kMicrosecond);
BENCHMARK(force_qp_2feet_1hand_cold__nlopt_slsqp)->Unit(benchmark::kMicrosecond);
BENCHMARK(force_qp_2feet_1hand_cold__clp)->Unit(benchmark::kMicrosecond);
BENCHMARK(qp_dense)->Arg(10)->Arg(20)->Arg(40)->Arg(60)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
