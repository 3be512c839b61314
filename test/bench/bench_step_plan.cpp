// Footstep plans with TORO's capability map (Sec. III) over the seeded terrain families of
// mc/steps/terrain_family.hpp, and the same search with the stance IK in place of the map.
//   BENCH capability_map_build               s   the map's build (recorded in it; built here when missing or stale)
//   BENCH step_plan_<family>_median          ms  over 15 cases of each family, failures timed too
//   BENCH step_plan_family_success           %   over 5 x 24 = 120 cases, each with a path by construction
//   BENCH step_plan_online_ik_median         ms  the baseline on 6 stairs cases
//   BENCH step_plan_speedup_vs_online_ik     x   its total time over ours on the same cases
// The baseline is the same best-first search over the same grid of steps (the map's grid, every
// candidate), each stance checked when it is expanded by the validator that builds the map
// (a standing start and one restart): what a planner without a capability map does.
// Usage: bench_step_plan URDF CAPABILITY_YAML CAPABILITY_MAP
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_stats.hpp"
#include "capability_map_file.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/steps/footstep_search.hpp"
#include "mc/steps/terrain_family.hpp"

namespace {

using mc::testing::median;

mc::FootstepGoal goal_of(const mc::TerrainCase& t, double time_limit) {
  mc::FootstepGoal g;
  g.stance = t.goal;
  g.time_limit = time_limit;
  return g;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: bench_step_plan URDF CAPABILITY_YAML CAPABILITY_MAP\n");
    return 2;
  }
  const std::string urdf = argv[1], options = argv[2], map_path = argv[3];
  try {
    const mc::Model model = mc::load_urdf_file(urdf);
    const mc::CapabilityConfig cfg = mc::load_capability_config(options);
    const mc::CapabilityMap map = mc::testing::load_or_build_capability_map(model, urdf, cfg, map_path);
    std::printf("capability map: %zu of %lld candidates reachable, built in %.0f s on %d threads\n",
                map.reachable.size(), static_cast<long long>(map.validated), map.build_seconds, map.threads);
    std::printf("BENCH capability_map_build %.1f s\n", map.build_seconds);

    const mc::FootstepSearchParams p = mc::testing::search_params();
    const mc::FootstepSearch search(map.steps(), p);
    std::printf("step set: %zu candidates in %zu columns, reach %.3f m\n", search.steps().candidates(),
                search.steps().columns(mc::Foot::kLeft).size(), search.steps().reach());

    // Every step of a plan is a step of the map: (dx, dy, dyaw) a column of the step set relative
    // to the stance sole, dz within its heights (a tilted sole's yaw is its heading projected onto
    // the surface: within 0.05 rad). A plan that is not measures nothing.
    const std::vector<mc::StepColumn>& columns = search.steps().columns(mc::Foot::kLeft);
    const double half = 0.5 * cfg.grid.resolution + 1e-9;
    auto invalid_steps = [&](const mc::TerrainCase& t, const mc::FootstepPlan& plan) {
      mc::Pose feet[2] = {t.start_left, t.start_right};
      int bad = 0;
      for (const mc::FootPlacement& f : plan.steps) {
        const mc::StepCandidate s = mc::relative_step(feet[static_cast<int>(mc::other(f.foot))], f.sole, f.foot);
        bool found = false;
        for (const mc::StepColumn& c : columns)
          found |= std::fabs(c.dx - s.dx) < 1e-6 && std::fabs(c.dy - s.dy) < 1e-6 &&
                   std::fabs(c.dyaw - s.dyaw) < 0.05 && s.dz >= c.dz_min - half && s.dz <= c.dz_max + half;
        bad += !found;
        feet[static_cast<int>(f.foot)] = f.sole;
      }
      return bad;
    };

    // Medians per family and the success over every family.
    int ok = 0, total = 0, invalid = 0;
    bool trivial = false;
    for (const std::string& family : mc::terrain_families()) {
      std::vector<double> ms, steps;
      for (uint64_t seed = 1; seed <= 24; ++seed, ++total) {
        const mc::TerrainCase t = mc::make_terrain(family, seed);
        const mc::Vec3 mid = 0.5 * (t.start_left.p + t.start_right.p);
        trivial |= (t.goal.p - mid).norm() < 1.0;  // a start at its goal measures nothing
        const mc::FootstepPlan plan =
            search.plan(mc::testing::support_index(t.surfaces, p), t.start_left, t.start_right, goal_of(t, 1.0));
        if (seed <= 15) ms.push_back(plan.planning_time * 1e3);
        if (plan.status == mc::FootstepStatus::kOk) {
          ++ok;
          steps.push_back(static_cast<double>(plan.steps.size()));
          invalid += invalid_steps(t, plan);
        } else {
          std::printf("FAILED %s seed %llu (%s): %s: %s\n", family.c_str(), static_cast<unsigned long long>(seed),
                      t.description.c_str(), mc::to_string(plan.status), plan.message.c_str());
        }
      }
      std::printf("%s: median %.0f steps\n", family.c_str(), median(steps));
      if (family == "mixed" && median(steps) < 20) {
        std::fprintf(stderr, "bench_step_plan: the mixed course is %.0f steps, not 20 or more\n", median(steps));
        return 1;
      }
      std::printf("BENCH step_plan_%s_median %.2f ms\n", family.c_str(), median(ms));
    }
    if (invalid > 0) {
      std::fprintf(stderr, "bench_step_plan: %d planned steps are not steps of the capability map\n", invalid);
      return 1;
    }
    if (trivial) {
      std::fprintf(stderr, "bench_step_plan: a case starts within 1 m of its goal: a trivial problem\n");
      return 1;
    }
    std::printf("BENCH step_plan_family_success %.1f %%\n", 100.0 * ok / total);

    // The baseline: every candidate of the grid, each expanded stance checked by the stance IK.
    std::vector<mc::StepCandidate> grid = cfg.grid.candidates();
    const mc::FootstepSearch online(mc::StepSet(grid, cfg.grid.resolution), p);
    mc::CapabilityValidator validator(model, cfg.options);
    const mc::StepCheck ik = [&](const mc::StepCandidate& s) { return validator.validate(s).reachable; };
    double ours_s = 0, theirs_s = 0;
    std::vector<double> theirs_ms;
    int theirs_ok = 0;
    int64_t checks = 0;
    for (uint64_t seed = 1; seed <= 6; ++seed) {
      const mc::TerrainCase t = mc::make_terrain("stairs", seed);
      const mc::SupportIndex index = mc::testing::support_index(t.surfaces, p);
      const mc::FootstepPlan a = search.plan(index, t.start_left, t.start_right, goal_of(t, 1.0));
      const mc::FootstepPlan b = online.plan(index, t.start_left, t.start_right, goal_of(t, 60.0), ik);
      ours_s += a.planning_time, theirs_s += b.planning_time;
      theirs_ms.push_back(b.planning_time * 1e3);
      theirs_ok += b.status == mc::FootstepStatus::kOk;
      checks += b.checks;
      std::printf(
          "stairs seed %llu: map %s in %.1f ms (%zu steps), online IK %s in %.0f ms (%lld IK checks, %lld "
          "refused, %zu steps)\n",
          static_cast<unsigned long long>(seed), mc::to_string(a.status), a.planning_time * 1e3, a.steps.size(),
          mc::to_string(b.status), b.planning_time * 1e3, static_cast<long long>(b.checks),
          static_cast<long long>(b.refused), b.steps.size());
    }
    std::printf("online IK: %d of 6 planned, %lld IK checks\n", theirs_ok, static_cast<long long>(checks));
    std::printf("BENCH step_plan_online_ik_median %.0f ms\n", median(theirs_ms));
    std::printf("BENCH step_plan_speedup_vs_online_ik %.0f x\n", theirs_s / std::max(ours_s, 1e-9));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_step_plan: %s\n", e.what());
    return 1;
  }
}
