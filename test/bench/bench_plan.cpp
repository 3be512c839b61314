// Whole multi-contact plans (Sec. V-D) for the paper's three 0.05 m steps with the handrail and
// for building stairs with 0.15 m risers, over 20 seeds each. BENCH: mean and worst planning
// time, success rate, the motion's duration (median over the seeds; for seed 1 also the same path
// at rest at every node, the seconds of motion each limit sets: motion_bound_by_<limit>, and
// take_over: what the controller spends on its thread to take the plan over).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "bench_stats.hpp"
#include "mc/control/supervisor.hpp"
#include "mc/plan/sequence_planner.hpp"
#include "model_fixtures.hpp"
#include "scene.hpp"
#include "stairs_fixture.hpp"

namespace {

std::vector<mc::Obstacle> obstacles(const std::string& scene) {
  return mc::testing::scene_obstacles(mc::load_scene(std::string(MC_CONFIG_DIR) + "/scenes/" + scene + ".yaml"));
}

void run(const char* name, const std::string& scene, const mc::ContactSequence& seq, int seeds) {
  const mc::Model& m = mc::testing::toro();
  mc::CollisionChecker checker(m, obstacles(scene), mc::Configuration::neutral(m));
  std::vector<double> times, motions;
  int ok = 0;
  // per transition, over the seeds: time in the stance IK and in CBiRRT, attempts
  std::vector<mc::TransitionStats> total;
  for (int seed = 1; seed <= seeds; ++seed) {
    mc::SequencePlanOptions o;
    o.stance = mc::testing::toro_stance_options();
    o.stance.seed = static_cast<uint64_t>(seed);
    o.path.seed = static_cast<uint64_t>(seed);
    const mc::SequencePlan plan = mc::plan_sequence(m, &checker, seq, mc::testing::crouched_start(m), o);
    times.push_back(plan.planning_time);
    ok += plan.ok;
    if (plan.ok) motions.push_back(plan.duration);
    if (seed == 1 && plan.ok) {  // the same path (same seed) at rest at every node, under the same bounds
      o.through_nodes = false;
      const mc::SequencePlan stops = mc::plan_sequence(m, &checker, seq, mc::testing::crouched_start(m), o);
      if (stops.ok && stops.waypoints.size() == plan.waypoints.size()) {
        std::printf("BENCH plan_%s_motion_through_nodes %.1f s\n", name, plan.duration);
        std::printf("BENCH plan_%s_motion_at_rest_every_node %.1f s\n", name, stops.duration);
        std::printf("BENCH plan_%s_motion_speedup %.2f x\n", name, stops.duration / plan.duration);
      }
      // what whole_body_ctrl spends, on its control thread, to take the plan over (its reference,
      // the blend from the current posture, the controller's workspace for every shape)
      mc::Supervisor supervisor(m, mc::SupervisorConfig{});
      supervisor.tick(0.0, plan.waypoints.front().config, Eigen::VectorXd::Zero(m.nv()));
      const auto t0 = std::chrono::steady_clock::now();
      const std::string refused = supervisor.follow(plan, 1);
      const double take_over = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (refused.empty()) {
        std::printf("BENCH plan_%s_take_over %.1f ms\n", name, 1e3 * take_over);
        std::printf("BENCH plan_%s_waypoints %zu 1\n", name, plan.waypoints.size());
      } else {
        std::fprintf(stderr, "%s: the controller refused the plan: %s\n", name, refused.c_str());
      }
      for (const auto& [limit, seconds] : plan.motion_bound_by) {  // what sets the duration
        std::string key = limit;
        std::replace_if(
            key.begin(), key.end(), [](char c) { return !std::isalnum(static_cast<unsigned char>(c)); }, '_');
        std::printf("BENCH plan_%s_motion_bound_by_%s %.1f s\n", name, key.c_str(), seconds);
      }
    }
    if (!plan.ok && std::getenv("MC_BENCH_VERBOSE"))
      std::fprintf(stderr, "%s seed %d: %s\n", name, seed, plan.message.c_str());
    if (std::getenv("MC_BENCH_VERBOSE"))
      for (const auto& t : plan.transitions)
        if (t.stance_time + t.path_time > 1.0)
          std::fprintf(stderr, "%s seed %d: %s took %.2f s (stance %.2f s, %d attempts)\n", name, seed, t.name.c_str(),
                       t.stance_time + t.path_time, t.stance_time, t.attempts);
    if (std::getenv("MC_BENCH_VERBOSE"))
      for (const auto& t : plan.transitions)
        for (const auto& f : t.failures)
          std::fprintf(stderr, "%s seed %d: %s failed: %s\n", name, seed, t.name.c_str(), f.c_str());
    total.resize(std::max(total.size(), plan.transitions.size()));
    for (size_t k = 0; k < plan.transitions.size(); ++k) {
      total[k].name = plan.transitions[k].name;
      total[k].attempts += plan.transitions[k].attempts;
      total[k].stance_time += plan.transitions[k].stance_time;
      total[k].stance_iterations += plan.transitions[k].stance_iterations;
      total[k].stance_restarts += plan.transitions[k].stance_restarts;
      total[k].path_time += plan.transitions[k].path_time;
    }
  }
  if (std::getenv("MC_BENCH_VERBOSE"))
    for (size_t k = 0; k < total.size(); ++k)
      std::fprintf(stderr,
                   "%s transition %2zu %-22s attempts %4.2f  stance %6.3f s (%6.1f iterations, %4.1f restarts)  "
                   "path %6.3f s (means)\n",
                   name, k, total[k].name.c_str(), total[k].attempts / double(seeds), total[k].stance_time / seeds,
                   total[k].stance_iterations / double(seeds), total[k].stance_restarts / double(seeds),
                   total[k].path_time / seeds);
  double mean = 0;
  for (double t : times) mean += t / static_cast<double>(times.size());
  std::printf("BENCH plan_%s_time_mean %.3f s\n", name, mean);
  std::printf("BENCH plan_%s_time_max %.3f s\n", name, *std::max_element(times.begin(), times.end()));
  std::printf("BENCH plan_%s_success %.0f %%\n", name, 100.0 * ok / seeds);
  std::printf("BENCH plan_%s_contact_sets %zu 1\n", name, seq.size());
  if (!motions.empty()) std::printf("BENCH plan_%s_motion_duration %.1f s\n", name, mc::testing::median(motions));
  std::fflush(stdout);
}

}  // namespace

int main() {
  const int seeds = std::getenv("MC_BENCH_RUNS") ? std::atoi(std::getenv("MC_BENCH_RUNS")) : 20;
  run("stairs_paper_handrail", "stairs_paper", mc::testing::paper_stairs_sequence(), seeds);
  // config/scenes/stairs_building.yaml: 0.28 m treads from x = 0.25, 0.15 m risers, rail 0.9 m
  // above the noses at y 0.55, rising 0.15 / 0.28
  run("stairs_building_handrail", "stairs_building",
      mc::testing::stairs_sequence(0.39, 0.28, 0.15, 3, 0.55, 0.9, 0.15 / 0.28, {0.20, 0.60, 1.00}), seeds);
  return 0;
}
