description: The perception pipeline on the paper's stairs in real time - the TORO model, bullet_sim, whole_body_ctrl balancing, camera_sim rendering the head camera at 30 Hz, surface_mapper publishing SURFACE_MAP and OBSTACLE_MAP, and the channel monitor.
services:
  - name: model_publisher
    args: [--config, config/services/model_publisher.yaml]
  - name: whole_body_ctrl
    args: [--config, config/services/whole_body_ctrl.yaml]
  - name: bullet_sim
    args: [--config, config/services/bullet_sim.yaml]
  - name: camera_sim
    args: [--config, config/services/camera_sim.yaml]
  - name: surface_mapper
    args: [--config, config/services/surface_mapper.yaml]
  - name: channel_monitor
    args: [--config, config/services/channel_monitor.yaml]
