// contact_planner's terrain in map mode (Sec. II -> Sec. V): a scene_t made of what the robot
// perceived and knows, so that stances, collision and friction use it as they use a SCENE:
//  - a box under each SURFACE_MAP surface (support_solid: its top face the surface's rectangle,
//    down to below the lowest surface), so treads bring their risers;
//  - a patch under each sole: the robot stands on what is under its feet, which its own camera
//    never sees; a perceived surface whose plane passes within snap_height of a sole nearby is
//    the one the sole stands on, and is moved to the sole's height (the legs measure it better
//    than the camera does);
//  - the SCENE's graspable shapes (a handrail to grasp, as the paper placed hands by hand), and
//    those named in `affordances`.
// No other SCENE shape is used.
#pragma once

#include <string>
#include <vector>

#include "mc/model/spatial.hpp"
#include "mc/scene_t.hpp"
#include "mc/surface_map_t.hpp"

namespace mc {

struct MapTerrainOptions {
  double friction = 0.7;                 // assumed of perceived surfaces and under the soles
  double floor_thickness = 0.1;          // [m] the solids reach this far below the lowest surface
  std::vector<std::string> affordances;  // SCENE shapes kept besides the graspable ones
  Eigen::Vector2d sole_min = {-0.1, -0.05}, sole_max = {0.1, 0.05};  // sole rectangle [m]
  double sole_patch_margin = 0.02;                                   // [m] the patch is this much larger on each side
  double sole_patch_thickness = 0.02;                                // [m]
  double snap_height = 0.02;                                         // [m] a surface this close to a sole's height ...
  double snap_distance = 0.3;  // [m] ... with its boundary this close to the sole is under it
};

// `soles`: the poses of the soles in contact now (world frame). `notes` lists the surfaces left
// out and why.
void terrain_from_map(const surface_map_t& map, const scene_t& scene, const std::vector<Pose>& soles,
                      const MapTerrainOptions& options, scene_t& out, std::vector<std::string>& notes);

}  // namespace mc
