description: The pipeline so far - the TORO model, the Bullet simulation of the paper's stairs in real time, the contact planner, the balancing controller, the channel monitor, and the viewer (http://127.0.0.1:8765/).
services:
  - name: model_publisher
    args: [--config, config/services/model_publisher.yaml]
  - name: whole_body_ctrl
    args: [--config, config/services/whole_body_ctrl.yaml]
  - name: contact_planner
    args: [--config, config/services/contact_planner.yaml]
  - name: bullet_sim
    args: [--config, config/services/bullet_sim.yaml]
  - name: channel_monitor
    args: [--config, config/services/channel_monitor.yaml]
  - name: viewer
    args: [--config, config/services/viewer.yaml]
