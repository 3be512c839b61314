# Every LCM channel of the pipeline, defined once. The build generates mc/channels.hpp from this
# file; `scripts/mc replay --only SERVICE` reads `publishers` to know what SERVICE would recompute.
#   CHANNEL: {type: LCM type, publishers: [services that publish it],
#             wall_clock: [fields that depend on wall time (how long planning took), which
#                          `mc replay --check` leaves out],
#             answers: INPUT (each message answers the INPUT of its utime, which the service may
#                      drop unseen while busy: `mc replay --check` feeds only the answered ones),
#             reads: CHANNEL (an answer also reads CHANNEL's message of its input's utime, the
#                    robot's state at an image's time: without it a replay reads another)}
ROBOT_MODEL:          {type: mc.robot_model_t,          publishers: [model_publisher]}
EST_ROBOT_STATE:      {type: mc.robot_state_t,          publishers: [bullet_sim]}
ROBOT_COMMAND:        {type: mc.joint_command_t,        publishers: [whole_body_ctrl]}
CAMERA_DEPTH:         {type: mc.depth_image_t,          publishers: [camera_sim]}
SURFACE_MAP:          {type: mc.surface_map_t,          publishers: [surface_mapper], answers: CAMERA_DEPTH,
                       reads: EST_ROBOT_STATE}
OBSTACLE_MAP:         {type: mc.obstacle_map_t,         publishers: [surface_mapper]}
FOOTSTEP_REQUEST:     {type: mc.footstep_request_t,     publishers: [operator, mission]}
FOOTSTEP_PLAN:        {type: mc.footstep_plan_t,        publishers: [step_planner], wall_clock: [planning_time]}
CONTACT_PLAN_REQUEST: {type: mc.contact_plan_request_t, publishers: [operator, whole_body_ctrl, mission]}
WHOLE_BODY_PLAN:      {type: mc.whole_body_plan_t,      publishers: [contact_planner], wall_clock: [planning_time, start_utime]}
CONTROLLER_STATUS:    {type: mc.controller_status_t,    publishers: [whole_body_ctrl], wall_clock: [compute_time]}
SIM_COMMAND:          {type: mc.sim_command_t,          publishers: [operator, whole_body_ctrl]}
SCENE:                {type: mc.scene_t,                publishers: [bullet_sim]}
MISSION_GOAL:         {type: mc.mission_goal_t,         publishers: [operator]}
MISSION_STATUS:       {type: mc.mission_status_t,       publishers: [mission]}
MC_STATUS:            {type: mc.service_status_t,       publishers: ["*"]}
