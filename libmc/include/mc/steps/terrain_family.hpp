// Seeded families of terrain for footstep planning (Sec. III): stairs, stepping stones, debris
// fields, ramps and a mixed course of all four. Each case is a map of support surfaces, the
// start soles and a goal stance; the parameters are drawn from ranges a humanoid of TORO's size
// can walk (TerrainRanges), so every case has a path by construction, and each case says what
// was drawn. A case is placed at a random heading and offset, so that nothing depends on the
// world's axes. Used by the tests and benches of the step planner and by the planner families.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mc/steps/support_index.hpp"

namespace mc {

// The ranges the families draw from [m, rad]. Treads and stones hold the footprint with its
// margin; rises, gaps and tilts stay inside a leg's step (0.35 m forward, +-0.2 m up or down)
// and the planner's max_tilt.
struct TerrainRanges {
  double rise_min = 0.05, rise_max = 0.18;    // stairs
  double tread_min = 0.25, tread_max = 0.35;  // stairs
  int stairs_min = 3, stairs_max = 7;
  double stone_min = 0.25, stone_max = 0.4;  // side of a square stone
  double gap_min = 0.05, gap_max = 0.12;     // between stones along the way
  double stone_height = 0.06;                // +- of a stone's top about the ground
  double block_min = 0.25, block_max = 0.6;  // debris
  double block_height_min = 0.03, block_height_max = 0.15;
  int blocks = 14;
  double ramp_pitch_min = 0.05, ramp_pitch_max = 0.2;
  double ramp_length_min = 1.0, ramp_length_max = 2.0;
  bool random_placement = true;  // a random heading in [-pi, pi) and offset of +-2 m
};

struct TerrainCase {
  std::string family;  // "stairs", "stones", "debris", "ramp" or "mixed"
  uint64_t seed = 0;
  std::string description;  // what was drawn
  std::vector<StepSurface> surfaces;
  Pose start_left, start_right;  // the soles
  Pose goal;                     // the goal stance: the soles' midpoint, x forward
};

const std::vector<std::string>& terrain_families();
// Throws std::invalid_argument for an unknown family.
TerrainCase make_terrain(const std::string& family, uint64_t seed, const TerrainRanges& ranges = {});

// A horizontal rectangle, or one tilted by `pitch` about y through its x0 edge (the far edge
// higher for pitch > 0); counter-clockwise from above.
StepSurface terrain_rect(int64_t id, double x0, double x1, double y0, double y1, double z, double pitch = 0);

}  // namespace mc
