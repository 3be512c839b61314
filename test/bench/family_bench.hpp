// What the terrain-family benches (bench_plan_family, bench_climb_family) share: TORO, its
// capability map, the step planner's search as step_planner.yaml sets it, the planner's family
// ranges and the standing start, from the benches' arguments URDF CAPABILITY_YAML CAPABILITY_MAP.
#pragma once

#include <cstdlib>
#include <string>

#include "capability_map_file.hpp"
#include "mc/model/urdf_loader.hpp"
#include "mc/steps/terrain_family.hpp"
#include "stairs_fixture.hpp"

namespace mc::testing {

struct FamilyBench {
  Model model;
  CapabilityMap map;
  FootstepSearchParams params = search_params();
  FootstepSearch search;
  TerrainRanges ranges = planner_terrain_ranges();
  ComConfiguration standing;

  FamilyBench(const std::string& urdf, const std::string& capability_yaml, const std::string& map_path)
      : model(load_urdf_file(urdf)),
        map(load_or_build_capability_map(model, urdf, load_capability_config(capability_yaml), map_path)),
        search(map.steps(), params),
        standing(crouched_start(model)) {}
};

// An integer from the environment, or `fallback` when it is not set.
inline int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : fallback;
}

// Why a generated case measures nothing (its start within 1 m of its goal), or "".
inline std::string trivial_case(const TerrainCase& t) {
  const Vec3 mid = 0.5 * (t.start_left.p + t.start_right.p);
  if ((t.goal.p - mid).norm() < 1.0) return "its start is within 1 m of its goal";
  return "";
}

}  // namespace mc::testing
