// The capability map's options and grid from a robot's YAML (config/robots/toro/capability.yaml):
// read by mc_capability_map, which builds the map, and by step_planner, which refuses a map built
// with other options (its key differs). Errors name the file and the key.
#pragma once

#include <string>

#include "mc/steps/capability_map.hpp"

namespace mc {

struct CapabilityConfig {
  CapabilityOptions options;
  CapabilityGrid grid;
  std::string source;  // the file
};

CapabilityConfig load_capability_config(const std::string& file);

}  // namespace mc
