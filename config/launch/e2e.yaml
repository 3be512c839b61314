description: Fig. 1 end to end on the building stairs approached from 1 m - bullet_sim, camera_sim, surface_mapper, step_planner on the perceived surfaces, contact_planner on the perceived terrain (the handrail from SCENE), whole_body_ctrl, and the mission that walks to the goal stance segment by segment.
# depth images are 0.6 MB each at 30 Hz (20 MB/s): --record keeps one a second (mc view shows
# what the camera saw); a log for `mc replay --check` of surface_mapper needs them all
record_decimate: {CAMERA_DEPTH: 30}
services:
  - name: model_publisher
    args: [--config, config/services/model_publisher.yaml]
  - name: whole_body_ctrl
    args: [--config, config/services/whole_body_ctrl.yaml]
  - name: bullet_sim
    args: [--config, config/services/bullet_sim_approach.yaml]
  - name: camera_sim
    args: [--config, config/services/camera_sim.yaml]
  - name: surface_mapper
    args: [--config, config/services/surface_mapper.yaml]
  - name: step_planner
    args: [--config, config/services/step_planner.yaml]
  - name: contact_planner
    args: [--config, config/services/contact_planner_map.yaml]
  - name: mission
    args: [--config, config/services/mission.yaml]
  - name: channel_monitor
    args: [--config, config/services/channel_monitor.yaml]
  - name: viewer
    args: [--config, config/services/viewer.yaml]
