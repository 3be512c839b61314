// Seeded families of terrain for footstep planning (Sec. III): stairs, stepping stones, debris
// fields, ramps and a mixed course of all four. Each case is a map of support surfaces, rails
// along its stairs (when drawn), the start soles and a goal stance; the parameters are drawn
// from ranges (TerrainRanges). The default ranges are ones a humanoid of TORO's size can walk,
// so every case has a path by construction; planner_terrain_ranges() are the wider ranges of the
// multi-contact planner's families, some of whose cases have none (a gap beyond any step). Each
// case says what was drawn. A case is placed at a random heading and offset, so that nothing
// depends on the world's axes. Used by the tests and benches of the step planner and of the
// multi-contact planner (mc/families/terrain_problem.hpp).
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
  double stone_lateral = 0;  // +- of each row's shift across the way (stepping stones)
  double block_max_yaw = 0;  // [rad] +- of each debris block's turn about z (0: along the way)
  // Rails along stairs: when `rails`, each staircase draws none, left, right or both, their
  // axes rail_height above the noses' line, rail_offset beyond the treads' sides and
  // rail_overhang beyond the first and last nose.
  bool rails = false;
  double rail_height = 0.9, rail_offset = 0.05, rail_overhang = 0.3, rail_radius = 0.02;
  bool random_placement = true;  // a random heading in [-pi, pi) and offset of +-2 m
};

// The multi-contact planner's families (issue 15): stairs of 0.05-0.18 m rises, 0.22-0.35 m
// treads and 3-6 steps with rails left, right, both or none 0.9 m above the noses; ramps of
// 0-15 degrees; stepping stones with gaps of 0.05-0.4 m and lateral offsets; debris boxes
// 0.02-0.08 m high at random yaw.
TerrainRanges planner_terrain_ranges();

// A rail to hold: a cylinder about the segment a-b.
struct TerrainRail {
  std::string side;                         // "left" or "right" of the way
  Vec3 a = Vec3::Zero(), b = Vec3::Zero();  // the axis' ends, `a` at the bottom of the stairs' way
  double radius = 0.02;
};

struct TerrainCase {
  std::string family;  // "stairs", "stones", "debris", "ramp" or "mixed"
  uint64_t seed = 0;
  std::string description;  // what was drawn
  std::vector<StepSurface> surfaces;
  std::vector<TerrainRail> rails;
  Pose start_left, start_right;  // the soles
  Pose goal;                     // the goal stance: the soles' midpoint, x forward
};

const std::vector<std::string>& terrain_families();
// Throws std::invalid_argument for an unknown family.
TerrainCase make_terrain(const std::string& family, uint64_t seed, const TerrainRanges& ranges = {});

// A horizontal rectangle, or one tilted by `pitch` about y through its x0 edge (the far edge
// higher for pitch > 0); counter-clockwise from above.
StepSurface terrain_rect(int64_t id, double x0, double x1, double y0, double y1, double z, double pitch = 0);
// A horizontal rectangle of sides (lx, ly) about (cx, cy) turned by `yaw` about z.
StepSurface terrain_turned_rect(int64_t id, double cx, double cy, double lx, double ly, double yaw, double z);

}  // namespace mc
