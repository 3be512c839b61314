# The capability map of TORO's steps (Sec. III-A): what `scripts/mc capability` validates and
# step_planner checks its map against (a map built with other options is stale).
stance_sole: r_sole                # frames of toro.urdf; the map holds LEFT swing steps
swing_sole: l_sole
singular_joints: [l_knee, r_knee]  # joints whose zero is singular (kept bent, Sec. V-A)
max_restarts: 1                    # of the stance IK from a standing start (none from a warm start)
# A sole's contact as contact_planner plans its stances (config/services/contact_planner.yaml),
# so that a step of the map is one the planner can take: the 0.2 x 0.1 m sole inside
# stance.cop_margin (0.05, 0.025), friction 0.7 (perceived surfaces) x feet.friction_margin
# 0.875 x 0.85 (0.52, below the planner's stance.friction_scale 0.92 of the cone's inscribed
# octagon: 0.56), torsion 0.02 x stance.torsion_scale 0.25, and on one sole
# the joints within stance.single_support_torque_scale of their limits. A map validated with
# the controller's full sole admitted touchdowns the planner then refused ("joint limits
# violated", "not quasi-statically stable" on the stepping stones).
sole:
  friction: 0.52
  torsional_friction: 0.005
  min_normal_force: 10.0           # [N]
  rect_min: [-0.05, -0.025]        # [m] CoP rectangle in the sole frame
  rect_max: [0.05, 0.025]
single_support_torque_scale: 0.8
grid:                              # the swing sole relative to the stance sole
  resolution: 0.025                # [m] in x, y and z
  x: [-0.2, 0.45]
  y: [0.1, 0.45]
  z: [-0.2, 0.2]
  headings: 18
  heading_span_deg: 150.0          # centred on straight ahead
