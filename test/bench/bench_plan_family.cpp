// Whole multi-contact plans over the seeded terrain families of issue 15 (planner_terrain_ranges:
// stairs with rails left, right, both or none, ramps to 15 degrees, stepping stones with gaps to
// 0.4 m, debris at random yaw, mixed courses), posed as the perceived pipeline poses them
// (mc/families/terrain_problem.hpp): footsteps from the step planner with TORO's capability
// map, surfaces as solids, hand candidates along the rails, then plan_sequence().
//   BENCH plan_family_<family>_success      %   of the cases not shown infeasible
//   BENCH plan_family_<family>_infeasible   1   cases the step planner shows to have no path
//   BENCH plan_family_<family>_time_median  s   footsteps + contact plan, failures timed too
//   BENCH plan_family_<family>_time_max     s
// A case is infeasible when the step planner finds no chain of surfaces within a step of the
// map leading to the goal (its message names where the chain breaks), or searches every stance
// its step set reaches without reaching the goal; a search that spends its budget (20 000
// expansions, step_planner.yaml's) is a failure. Every such case and every failure is printed
// with its reason and the drawn parameters.
// Usage: bench_plan_family URDF CAPABILITY_YAML CAPABILITY_MAP
// Footsteps get 20 000 expansions, the contact plan 120 s (contact_planner's max_time_limit: a mixed course
// has 60-80 contact sets).
// Environment: MC_PLAN_FAMILY_CASES (default 10 per family), MC_PLAN_FAMILY (one family),
// MC_PLAN_FAMILY_SEED (one seed), MC_BENCH_VERBOSE (every transition's failures).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bench_stats.hpp"
#include "family_bench.hpp"
#include "mc/families/terrain_problem.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/plan/sequence_planner.hpp"
#include "stairs_fixture.hpp"

namespace {

using mc::testing::median;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: bench_plan_family URDF CAPABILITY_YAML CAPABILITY_MAP\n");
    return 2;
  }
  const std::string urdf = argv[1];
  try {
    const mc::testing::FamilyBench bench(urdf, argv[2], argv[3]);
    const mc::Model& model = bench.model;
    const int cases = mc::testing::env_int("MC_PLAN_FAMILY_CASES", 10),
              only_seed = mc::testing::env_int("MC_PLAN_FAMILY_SEED", 0);
    const char* only_family = std::getenv("MC_PLAN_FAMILY");
    const bool verbose = std::getenv("MC_BENCH_VERBOSE") != nullptr;

    for (const std::string& family : mc::terrain_families()) {
      if (only_family && family != only_family) continue;
      std::vector<double> times;
      int ok = 0, infeasible = 0, tried = 0;
      for (int seed = 1; seed <= cases; ++seed) {
        if (only_seed && seed != only_seed) continue;
        ++tried;
        const mc::TerrainCase t = mc::make_terrain(family, static_cast<uint64_t>(seed), bench.ranges);
        if (const std::string why = mc::testing::trivial_case(t); !why.empty()) {  // it would measure nothing
          std::fprintf(stderr, "bench_plan_family: %s seed %d: %s\n", family.c_str(), seed, why.c_str());
          return 1;
        }
        const auto t0 = std::chrono::steady_clock::now();
        const mc::FootstepPlan steps = mc::testing::case_footsteps(bench.search, bench.params, t);
        const std::string what = family + " seed " + std::to_string(seed) + " (" + t.description + ")";
        if (steps.status != mc::FootstepStatus::kOk) {
          times.push_back(seconds_since(t0));
          if (mc::testing::shows_no_path(steps)) {
            ++infeasible;
            std::printf("INFEASIBLE %s: %s\n", what.c_str(), steps.message.c_str());
          } else {
            std::printf("FAILED %s: footsteps: %s: %s\n", what.c_str(), mc::to_string(steps.status),
                        steps.message.c_str());
          }
          continue;
        }
        const mc::TerrainProblem problem =
            mc::terrain_problem(model, t, steps.steps, bench.standing, mc::TerrainProblemOptions{});
        if (!problem.error.empty()) {
          times.push_back(seconds_since(t0));
          std::printf("FAILED %s: %s\n", what.c_str(), problem.error.c_str());
          continue;
        }
        mc::CollisionChecker checker(model, problem.obstacles, mc::Configuration::neutral(model));
        checker.set_sole_rectangle(mc::TerrainProblemOptions{}.sole_min, mc::TerrainProblemOptions{}.sole_max);
        mc::SequencePlanOptions o;
        o.stance = mc::testing::toro_stance_options();
        o.stance.seed = o.path.seed = static_cast<uint64_t>(seed);
        o.time_limit = 120;  // contact_planner's max_time_limit: the longest plan a request may ask for
        const mc::SequencePlan plan = mc::plan_sequence(model, &checker, problem.sequence, problem.start, o);
        times.push_back(seconds_since(t0));
        ok += plan.ok;
        std::printf("%s %s: %zu footsteps, %zu hand candidates, %zu contact sets, %.2f s%s%s\n",
                    plan.ok ? "OK" : "FAILED", what.c_str(), steps.steps.size(), problem.hands.size(),
                    problem.sequence.size(), times.back(), plan.ok ? "" : ": ", plan.ok ? "" : plan.message.c_str());
        if (verbose)
          for (const auto& tr : plan.transitions)
            for (const auto& f : tr.failures) std::printf("  %s failed: %s\n", tr.name.c_str(), f.c_str());
        std::fflush(stdout);
      }
      if (tried == 0) continue;
      const int solvable = tried - infeasible;
      std::printf("BENCH plan_family_%s_success %.1f %%\n", family.c_str(), solvable > 0 ? 100.0 * ok / solvable : 0.0);
      std::printf("BENCH plan_family_%s_infeasible %d 1\n", family.c_str(), infeasible);
      std::printf("BENCH plan_family_%s_time_median %.3f s\n", family.c_str(), median(times));
      std::printf("BENCH plan_family_%s_time_max %.3f s\n", family.c_str(),
                  *std::max_element(times.begin(), times.end()));
      std::fflush(stdout);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_plan_family: %s\n", e.what());
    return 1;
  }
}
