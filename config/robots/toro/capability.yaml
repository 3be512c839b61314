# The capability map of TORO's steps (Sec. III-A): what `scripts/mc capability` validates and
# step_planner checks its map against (a map built with other options is stale).
stance_sole: r_sole                # frames of toro.urdf; the map holds LEFT swing steps
swing_sole: l_sole
singular_joints: [l_knee, r_knee]  # joints whose zero is singular (kept bent, Sec. V-A)
max_restarts: 1                    # of the stance IK from a standing start (none from a warm start)
sole:                              # the contact of a sole, as whole_body_ctrl sees it
  friction: 0.7
  torsional_friction: 0.02
  min_normal_force: 10.0           # [N]
  rect_min: [-0.09, -0.045]        # [m] CoP rectangle in the sole frame (the 0.18 x 0.09 m contact)
  rect_max: [0.09, 0.045]
grid:                              # the swing sole relative to the stance sole
  resolution: 0.025                # [m] in x, y and z
  x: [-0.2, 0.45]
  y: [0.1, 0.45]
  z: [-0.2, 0.2]
  headings: 18
  heading_span_deg: 150.0          # centred on straight ahead
