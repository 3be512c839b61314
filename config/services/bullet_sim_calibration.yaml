# bullet_sim for `scripts/mc calibrate`: the robot on flat ground, its base held, in lockstep
# (mc_calibrate_depth sweep holds the posture by joint PD and turns the neck).
urdf: ../robots/toro/toro.urdf
scene: ../scenes/flat.yaml
mode: lockstep
fixed_base: true
