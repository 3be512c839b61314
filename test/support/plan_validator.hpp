// An independent check of a whole-body plan, waypoint by waypoint, from the plan's own
// numbers (not the planner's bookkeeping): contact frames within 1 mm and 0.01 rad, joints
// within limits, no collision with the robot itself or the scene (a contact may touch its
// support, a free foot may graze 2 mm), every wrench inside its contact model, static
// equilibrium of the published wrenches against gravity (the base rows of
// g(q) = sum J_i' F_i, in hip coordinates), and the joint torques that hold it within limits.
#pragma once

#include <string>

#include "mc/collision/collision_checker.hpp"
#include "mc/plan/sequence_planner.hpp"

namespace mc::testing {

struct PlanCheck {
  std::string error;                 // the first violation, "" when the plan is valid
  double max_frame_error = 0;        // [m]
  double max_equilibrium_error = 0;  // [N] or [N m]
  double max_torque_ratio = 0;       // |tau| / limit
  size_t waypoints = 0;
};

PlanCheck check_plan(const Model& model, CollisionChecker& checker, const SequencePlan& plan);

}  // namespace mc::testing
