// Fig. 5 of the paper on real problems: three CBiRRT problems taken from a plan of the paper's
// stairs (fig5_transitions.hpp: a hand attach, a foot lift, a CoM shift onto a changed
// support), each planned 50 times (seeds 1..50) for every step size epsilon by
//   jmulti          CBiRRT with J_multi (eq. 22)
//   berenson        the standard CBiRRT of Berenson et al.: extend in joint space, then project
//   ompl_projected  OMPL ProjectedStateSpace + RRTConnect, range = epsilon, our projection tolerance
// with the same time limit per run, every edge (the connecting one included) checked along its
// length in all three. Success counts every run; the median time counts a failure at the limit.
// BENCH per transition and aggregated over the three (named without a transition).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "fig5_transitions.hpp"
#include "mc/cbirrt/cbirrt.hpp"
#include "model_fixtures.hpp"

namespace {

struct Runs {
  std::vector<double> times;  // [s], failures at the limit
  int solved = 0;
  double node_time = 0;  // sum of planning time per node over runs with nodes
  int with_nodes = 0;
  void add(const mc::CbirrtResult& r, double limit) {
    times.push_back(r.solved ? r.planning_time : std::max(r.planning_time, limit));
    solved += r.solved;
    if (r.nodes > 0) node_time += r.time_per_node, ++with_nodes;
  }
  void add(const Runs& o) {
    times.insert(times.end(), o.times.begin(), o.times.end());
    solved += o.solved, node_time += o.node_time, with_nodes += o.with_nodes;
  }
  double median() const {
    std::vector<double> t = times;
    std::sort(t.begin(), t.end());
    const size_t n = t.size();
    return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
  }
  double success() const { return 100.0 * solved / static_cast<double>(times.size()); }
};

void print(const std::string& name, const Runs& r) {
  std::printf("BENCH %s_success %.0f %%\n", name.c_str(), r.success());
  std::printf("BENCH %s_time_median %.2f ms\n", name.c_str(), 1e3 * r.median());
  if (r.with_nodes) std::printf("BENCH %s_time_per_node %.2f us\n", name.c_str(), 1e6 * r.node_time / r.with_nodes);
  std::fflush(stdout);
}

double env_or(const char* name, double fallback) {
  return std::getenv(name) ? std::atof(std::getenv(name)) : fallback;
}

}  // namespace

int main() {
  const mc::Model& m = mc::testing::toro();
  mc::CollisionChecker checker(m, mc::testing::stairs_obstacles(), mc::Configuration::neutral(m));
  std::vector<mc::testing::Fig5Transition> transitions;
  try {
    transitions = mc::testing::fig5_transitions(m, checker);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_cbirrt: %s\n", e.what());
    return 1;
  }
  for (const auto& t : transitions) {
    std::printf("BENCH cbirrt_problem_%s_joint_distance %.3f rad\n", t.name.c_str(), t.joint_distance);
    std::printf("BENCH cbirrt_problem_%s_com_motion %.3f m\n", t.name.c_str(), t.com_motion);
    std::printf("BENCH cbirrt_problem_%s_largest_motion %.3f m\n", t.name.c_str(), t.largest_motion);
  }
  const int runs = static_cast<int>(env_or("MC_BENCH_RUNS", 50));
  const double limit = env_or("MC_CBIRRT_TIME_LIMIT", 1.0);
  std::printf("BENCH cbirrt_time_limit %.2f s\n", limit);
  const char* variants[] = {"jmulti", "berenson", "ompl_projected"};
  for (double eps : {0.01, 0.02, 0.05, 0.1, 0.2}) {
    const std::string k = "eps" + std::to_string(static_cast<int>(eps * 100 + 0.5));
    double median[3] = {0, 0, 0};
    for (int v = 0; v < 3; ++v) {
      const std::string variant = variants[v];
      Runs all;
      for (const auto& t : transitions) {
        Runs per;
        for (int run = 0; run < runs; ++run) {
          mc::CbirrtOptions o;
          o.step = eps, o.seed = static_cast<uint64_t>(run + 1), o.time_limit = limit;
          o.use_null_space = variant != "berenson";
          o.shortcut_attempts = 0;  // the planner alone, as in Fig. 5
          o.free_contacts = t.leg.free_contacts;
          const mc::CbirrtResult r =
              variant == "ompl_projected"
                  ? mc::plan_ompl_projected(m, t.leg.chain, &checker, t.leg.q_start, t.leg.q_goal, o)
                  : mc::plan_cbirrt(m, t.leg.chain, &checker, t.leg.q_start, t.leg.q_goal, o);
          if (!r.solved && std::getenv("MC_BENCH_VERBOSE"))
            std::fprintf(stderr, "%s %s %s seed %d: %s\n", variant.c_str(), t.name.c_str(), k.c_str(), run + 1,
                         r.message.c_str());
          per.add(r, limit);
        }
        print("cbirrt_" + variant + "_" + t.name + "_" + k, per);
        all.add(per);
      }
      print("cbirrt_" + variant + "_" + k, all);  // aggregated over the three transitions
      median[v] = all.median();
    }
    std::printf("BENCH cbirrt_jmulti_%s_speedup_vs_ompl_projected %.2f x\n", k.c_str(), median[2] / median[0]);
    std::printf("BENCH cbirrt_jmulti_%s_speedup_vs_berenson %.2f x\n", k.c_str(), median[1] / median[0]);
    std::fflush(stdout);
  }
  return 0;
}
