// TORO's steps as a box, standing in for the capability map (built by the stance IK, twenty
// minutes) where a test needs a step set: forward -0.1..0.35 m, sideways 0.15..0.35 m, up or
// down 0.2 m, turning -0.3..0.3 rad, on the map's 0.025 m grid (left swing foot).
#pragma once

#include <vector>

#include "mc/steps/step_set.hpp"

namespace mc::test {

inline std::vector<StepCandidate> box_step_candidates(bool with_heights = true) {
  std::vector<StepCandidate> c;
  for (double dx = -0.1; dx <= 0.35 + 1e-9; dx += 0.025)
    for (double dy = 0.15; dy <= 0.35 + 1e-9; dy += 0.025)
      for (double dz = with_heights ? -0.2 : 0.0; dz <= (with_heights ? 0.2 : 0.0) + 1e-9; dz += 0.025)
        for (double dyaw = -0.3; dyaw <= 0.3 + 1e-9; dyaw += 0.15) c.push_back({dx, dy, dz, dyaw});
  return c;
}

}  // namespace mc::test
