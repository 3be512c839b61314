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

// The step planner's search parameters (config/services/step_planner.yaml's), the sole from
// capability.yaml.
inline FootstepSearchParams search_params(const CapabilityConfig& cfg) {
  FootstepSearchParams p;
  p.foot.length = cfg.options.sole_contact.rect_max.x() - cfg.options.sole_contact.rect_min.x();
  p.foot.width = cfg.options.sole_contact.rect_max.y() - cfg.options.sole_contact.rect_min.y();
  p.foot.margin = 0.01;
  return p;
}

}  // namespace mc::testing
