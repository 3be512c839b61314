# camera_sim: the head camera of the robot (frame head_camera_optical of
# config/robots/toro/toro.urdf: head_camera_joint pitches it 1.0 rad down from the head), an
# Asus Xtion-class structured-light camera. Every sensor term is in libmc's
# mc/perception/depth_sensor_model.hpp with its source.
camera_frame: head_camera_optical
width: 640                # [px]
height: 480               # [px]
horizontal_fov: 58.0      # [deg] Xtion data sheet
rate: 30.0                # [Hz] in the state's time
compress: false           # zlib: 3-4x smaller, a few ms per frame
robot_in_view: true       # legs and hands are in view when looking down
sensor:
  min_range: 0.5          # [m] Xtion data sheet
  max_range: 4.5          # [m]
  noise: true             # Nguyen, Izadi and Lovell 2012, eq. 2
  noise_a: 0.0012         # [m]
  noise_b: 0.0019         # [1/m]
  noise_z0: 0.4           # [m]
  noise_c: 0.0001         # [m^1.5]
  baseline: 0.075         # [m] Khoshelham and Elberink 2012
  disparity_focal: 580.0  # [px]
  disparity_subpixel: 8   # 1/8 px disparity steps
  max_incidence: 80.0     # [deg]
  edge_jump: 0.03
  edge_dropout: 0.5
  distortion: true        # what CLAMS (Teichman et al. 2013) calibrates away
  distortion_k0: 0.0
  distortion_k1: 0.008    # [1/m]
  seed: 1
pose_drift: {position: 0.0, yaw: 0.0, seed: 7}   # [m/sqrt(s)], [rad/sqrt(s)]: none
