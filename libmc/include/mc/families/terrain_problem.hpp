// A terrain case of mc/steps/terrain_family.hpp as the multi-contact planner's problem
// (Sec. III -> Sec. V), posed as the perceived pipeline poses it:
//  - each support surface becomes the solid of support_solid.hpp (its smallest rectangle, down
//    to below the lowest surface), so treads bring their risers and blocks their sides;
//  - each rail a graspable cylinder, with hand candidates along its axis (rail_grasps) for the
//    hand on its side of the way;
//  - the step planner's footsteps the foot contacts (full sole poses: a sole on a ramp is
//    tilted with it), the robot's soles where it stands the first set, and
//    build_contact_sequence() the sequence.
// Used by the planner-family test and bench.
#pragma once

#include <string>
#include <vector>

#include "mc/collision/collision_checker.hpp"
#include "mc/model/com_coordinates.hpp"
#include "mc/plan/contact_sequence.hpp"
#include "mc/steps/footstep_search.hpp"
#include "mc/steps/terrain_family.hpp"

namespace mc {

struct TerrainProblemOptions {
  std::string left_sole = "l_sole", right_sole = "r_sole";
  std::string left_hand = "l_grasp", right_hand = "r_grasp";
  Eigen::Vector2d sole_min = {-0.1, -0.05}, sole_max = {0.1, 0.05};  // [m] the sole's rectangle
  double friction = 0.7;                                             // of every surface
  double friction_margin = 0.875;                                    // the planner assumes this share of it
  double torsional_friction = 0.02, min_normal_force = 10;
  double floor_thickness = 0.1;   // [m] the solids reach this far below the lowest surface
  double grasp_spacing = 0.2;     // [m] between hand candidates along a rail
  double grasp_end_margin = 0.1;  // [m] no candidate nearer a rail's end
  SequenceOptions sequence;
};

struct TerrainProblem {
  std::vector<Obstacle> obstacles;  // surface_<id> solids, then rail_<k> cylinders
  ContactSet initial;               // the soles where the robot stands
  std::vector<Contact> footsteps, hands;
  ContactSequence sequence;
  ComConfiguration start;  // the standing configuration moved onto the case's start
  std::string error;       // why the case makes no problem (nothing else is meaningful then)
};

// The case's obstacles (see above); `error` names a surface that makes no solid.
std::vector<Obstacle> terrain_obstacles(const TerrainCase& terrain, const TerrainProblemOptions& options,
                                        std::string& error);

// `standing`: a configuration standing with both soles on a horizontal floor. Returns it moved
// (turned about z and shifted) so that its soles' midpoint and heading are those of `left` and
// `right`, the case's start soles.
ComConfiguration place_standing(const Model& model, const ComConfiguration& standing, const Pose& left,
                                const Pose& right, const TerrainProblemOptions& options);

// The problem of walking the footsteps `steps` (a footstep plan of the case) from `standing`
// placed on the case's start.
TerrainProblem terrain_problem(const Model& model, const TerrainCase& terrain, const std::vector<FootPlacement>& steps,
                               const ComConfiguration& standing, const TerrainProblemOptions& options);

}  // namespace mc
