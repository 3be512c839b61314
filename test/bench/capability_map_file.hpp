// TORO's capability map for the benches that plan footsteps: loaded from its file, or built
// (and saved) when the file is missing or was made of another model or other options.
#pragma once

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include "capability_config.hpp"
#include "mc/steps/capability_map.hpp"
#include "mc/steps/footstep_search.hpp"
#include "mc/steps/terrain_family.hpp"
#include "model_file.hpp"

namespace mc::testing {

inline CapabilityMap load_or_build_capability_map(const Model& model, const std::string& urdf,
                                                  const CapabilityConfig& cfg, const std::string& map_path) {
  const std::string hash = read_robot_model(urdf).content_hash, key = cfg.options.key(hash, cfg.grid);
  CapabilityMap map;
  if (std::ifstream(map_path).good()) {
    map = CapabilityMap::load(map_path);
    if (map.key == key && map.model_hash == hash) return map;
  }
  std::printf("no capability map of this model and these options at %s: building it (scripts/mc capability)\n",
              map_path.c_str());
  std::fflush(stdout);
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  map = build_capability_map(model, hash, cfg.options, cfg.grid, threads);
  map.save(map_path);
  return map;
}

// The step planner's search parameters and support clearance, as config/services/step_planner.yaml
// sets them (foot, margin, foot.clearance).
inline FootstepSearchParams search_params() {
  FootstepSearchParams p;
  p.foot.length = 0.18, p.foot.width = 0.09, p.foot.margin = 0.01;
  return p;
}
// The support index the step planner makes of `surfaces` with step_planner.yaml's foot.clearance
// and shin clearance.
inline SupportIndex support_index(const std::vector<StepSurface>& surfaces, const FootstepSearchParams& p) {
  SupportIndex index(surfaces, p.max_tilt, 0.1, 1.0, 0.015);
  index.set_shin_clearance(0.04, 0.09);
  return index;
}

// The footsteps of a terrain case, as step_planner plans them: its budget of 20 000 expansions
// and no wall-clock limit (a plan is a function of its inputs).
inline FootstepPlan case_footsteps(const FootstepSearch& search, const FootstepSearchParams& p, const TerrainCase& t) {
  FootstepGoal goal;
  goal.stance = t.goal;
  goal.max_expansions = 20000;
  goal.time_limit = 600;
  return search.plan(support_index(t.surfaces, p), t.start_left, t.start_right, goal);
}

// Whether a failed footstep plan proves the case has no path (no chain of surfaces within a step,
// or every stance its step set reaches searched), rather than a spent budget.
inline bool shows_no_path(const FootstepPlan& plan) {
  return plan.status == FootstepStatus::kNoPath && plan.message.rfind("no path within", 0) != 0;
}

}  // namespace mc::testing
