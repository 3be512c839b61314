// The viewer's messages to the page: each LCM message it shows as one JSON object with a "type"
// (the page's viewer.js reads them). Geometry is in the world frame, metres; quaternions are
// (w, x, y, z) as in pose_t.
#pragma once

#include <map>
#include <string>

#include "mc/controller_status_t.hpp"
#include "mc/depth_image_t.hpp"
#include "mc/footstep_plan_t.hpp"
#include "mc/mission_status_t.hpp"
#include "mc/model/model.hpp"
#include "mc/obstacle_map_t.hpp"
#include "mc/robot_model_t.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/scene_t.hpp"
#include "mc/service_status_t.hpp"
#include "mc/surface_map_t.hpp"
#include "mc/whole_body_plan_t.hpp"

namespace mc::viewer {

std::string model_json(const robot_model_t& m);
std::string scene_json(const scene_t& m);
std::string surfaces_json(const surface_map_t& m);
// Occupied voxels as their centres (and the shapes the map lists).
std::string obstacles_json(const obstacle_map_t& m);
std::string footsteps_json(const footstep_plan_t& m);
// Every `stride`-th pixel's point in the world frame (camera_pose), as a flat list, or "" with
// the reason in `error` for an image that does not decode.
std::string depth_points_json(const depth_image_t& m, int stride, std::string& error);
// The CoM path in at most `max_points` points (time, CoM, contact set; decimated evenly), the
// contact sets, and `max_stances` stances evenly spread for the ghosts: joint positions and the
// base pose that puts the model's CoM where the plan has it (with `model`; none without).
std::string plan_json(const whole_body_plan_t& m, const Model* model, int max_points = 600, int max_stances = 40);
// The joint names once, then states as arrays in that order.
std::string joint_names_json(const robot_state_t& m);
// `com`: the whole-body centre of mass computed from the state ([0] NaN when unknown);
// `receive_us`: wall time the state arrived (for the page's latency figure).
// friction: of the SCENE's shapes by name, for each contact's friction cone (0: unknown, no cone)
std::string state_json(const robot_state_t& m, const double com[3], int64_t receive_us,
                       const std::map<std::string, double>& friction = {});
// The heartbeats (each service's latest MC_STATUS and its age [s]), the controller's status and
// the mission's.
std::string status_json(const std::map<std::string, std::pair<service_status_t, double>>& services,
                        const controller_status_t* controller, const mission_status_t* mission);

}  // namespace mc::viewer
