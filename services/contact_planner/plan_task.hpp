// From a CONTACT_PLAN_REQUEST to what libmc plans: the contact sequence and the start stance.
//
//   FROM_SEQUENCE   the request's sequence as given
//   FROM_FOOTSTEPS  the feet where the robot stands now, then the request's footsteps, with the
//                   request's hand candidates used where they help (build_contact_sequence);
//                   without any, the task file's, else candidates along every graspable
//                   cylinder of the scene for the hand on its side
//   FROM_SCENE      the same with footsteps and hand candidates of config/tasks/SCENE.yaml
//
// Every unilateral contact must lie on a surface of the scene (its friction is that surface's
// times a margin, unless the sequence gives it) and every bilateral one on a shape.
#pragma once

#include <string>

#include "mc/collision/collision_checker.hpp"
#include "mc/contact_plan_request_t.hpp"
#include "mc/convert/robot_state.hpp"
#include "mc/model/com_coordinates.hpp"
#include "mc/plan/contact_sequence.hpp"
#include "mc/scene_t.hpp"

namespace mc {

struct FootContactOptions {
  std::string left_frame = "l_sole", right_frame = "r_sole";
  Eigen::Vector2d rect_min = {-0.1, -0.05}, rect_max = {0.1, 0.05};  // sole rectangle [m]
  double friction_margin = 0.875;  // the planner assumes this fraction of the surface's friction
  double torsional_friction = 0.02;
  double min_normal_force = 10;
  double surface_tolerance = 0.005;                           // [m] a sole this close to a shape stands on it
  double grasp_tolerance = 0.05;                              // [m] a hand contact this close to a shape holds it
  std::string left_hand = "l_grasp", right_hand = "r_grasp";  // grasp frames
  double grasp_spacing = 0.2;  // [m] between the candidates on a graspable shape without a task's
  SequenceOptions sequence;
};

struct PlanTask {
  ContactSequence sequence;
  ComConfiguration start;
  std::string error;  // why the request cannot be planned (nothing else is set then)
};

// `checker` holds the scene's obstacles in the order of `scene.shapes`.
PlanTask make_plan_task(const Model& model, const CollisionChecker& checker, const scene_t& scene,
                        const convert::RobotState& state, const contact_plan_request_t& request,
                        const std::string& task_dir, const FootContactOptions& options);

}  // namespace mc
