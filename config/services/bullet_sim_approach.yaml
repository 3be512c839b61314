# bullet_sim for the end-to-end demo: the building stairs approached from 1 m, in real time.
urdf: ../robots/toro/toro.urdf
scene: ../scenes/stairs_building_approach.yaml
mode: realtime            # or lockstep: one tick per ROBOT_COMMAND, N per SIM_COMMAND STEP
timestep: 0.001           # [s]
state_rate: 1000          # [Hz] EST_ROBOT_STATE
solver_iterations: 100   # at most
solver_residual: 1.0e-6  # stop early once converged
solver_sor: 1.0           # Gauss-Seidel over-relaxation (1.3 leaves a dropped robot jittering)
contact: {stiffness: 3.0e6, damping: 1.0e4, erp: 0.6, friction_anchors: true, warm_start: 0.85,
          link_space: true}
command_timeout: 0.05     # [s] without ROBOT_COMMAND: the safe behaviour below
timeout_behaviour: damp   # or limp
timeout_damping: 5.0      # [N m s/rad]
ft_sensors: [l_ankle_ft, r_ankle_ft, l_wrist_ft, r_wrist_ft]
imu_frame: pelvis
noise: {seed: 1, base_position: 0.0, base_orientation: 0.0, base_drift: 0.0, joint_position: 0.0}
