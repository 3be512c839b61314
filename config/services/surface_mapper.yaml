# surface_mapper: Sec. II on the head camera's depth images.
multipliers: ../robots/toro/depth_multipliers.txt  # CLAMS multipliers, relative to this file ('' =
                          # none); `scripts/mc calibrate` makes them (`scripts/mc up` does when missing)
queue: latest             # latest: drop frames while busy (live); all: every frame in order (replay)
max_queue: 64
max_state_age: 0.05       # [s] self filter: the robot's state within this of the image
max_camera_speed: 3.0     # [m/s] faster between two frames: the pose jumped, the frame is skipped
max_camera_turn_rate: 6.0 # [rad/s]
segmentation:             # steps 3-4 on the image downsampled by analysis_scale (1: the paper's full resolution,
                          # with normal_window 7, normal_offset 3, flood_angle 0.10)
  {analysis_scale: 2, normal_window: 3, normal_offset: 2, flood_angle: 0.12, min_cluster_fraction: 0.01,
   max_tilt: 0.35}
# The camera pose is filtered (surface_map.hpp): odometry_noise [m, rad] per frame plus
# drift_per_metre^2 per metre the camera moves is the prediction's variance, and drift_floor +
# drift_per_metre x (metres moved) bounds any alignment. The simulated robot's odometry is exact
# (camera_sim's pose_drift is 0), hence the small values; on a robot, its odometry's errors.
map: {bins: 72, gain: 0.2, match_distance: 0.25, match_angle: 0.25, max_correction: 0.25,
      drift_floor: 0.01, drift_per_metre: 0.005,  # [m], [m/m]: how far the odometry may be off
      odometry_noise_position: 0.0001, odometry_noise_rotation: 0.0001,
      tilt_from_odometry: true,  # roll and pitch from the IMU: the alignment corrects x, y, z, yaw
      publish_after: 2}   # frames a surface is seen in before SURFACE_MAP carries it
obstacles:
  enabled: true
  every: 3                # insert every 3rd frame (10 Hz)
  publish_every: 15       # OBSTACLE_MAP at 2 Hz
  resolution: 0.05        # [m]
  size: [6.0, 6.0, 2.5]   # [m] centred on the first camera
  z_min: -0.25            # [m]
  self_padding: 0.03      # [m]
