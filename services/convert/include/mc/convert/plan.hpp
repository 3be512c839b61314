// SequencePlan <-> whole_body_plan_t.
//
// Waypoints are the planner's path nodes; the minimum-jerk timing starts and ends every
// segment at rest, so the velocities of a waypoint are zero. Wrenches follow the order of the
// waypoint's contact set; interaction end effectors are those of the sequence that are not in
// that set, with their pose at the waypoint.
#pragma once

#include <string>

#include "mc/model/model.hpp"
#include "mc/plan/sequence_planner.hpp"
#include "mc/whole_body_plan_t.hpp"

namespace mc::convert {

whole_body_plan_t to_msg(const Model& model, const SequencePlan& plan);

// The plan of a message for `model`, or an error naming what does not fit (joints, sets,
// wrench sizes). Configurations are rebuilt from y = (x_c, R_b, q).
struct DecodedPlan {
  SequencePlan plan;
  std::string error;
};
DecodedPlan to_plan(const Model& model, const whole_body_plan_t& m);

}  // namespace mc::convert
