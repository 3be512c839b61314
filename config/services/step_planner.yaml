# step_planner: footsteps over the support surfaces (Sec. III).
capability_map: ../robots/toro/capability_map.txt   # scripts/mc capability makes it (about 20 min)
capability_options: ../robots/toro/capability.yaml # what it must have been built with (its key)
surfaces: map             # map: SURFACE_MAP (perceived); scene: the SCENE's box tops (ground truth)
foot: {length: 0.18, width: 0.09, margin: 0.01, shin_clearance: 0.04, shin_height: 0.09}  # [m] TORO; margin: Sec. VIII
w0: 1.0                   # eq. (2) distance to the goal
w1: 0.3                   # eq. (2) heading
w2: 0.5                   # eq. (3) height changes (below w0: a step up must look like progress)
max_tilt: 0.3             # [rad]
max_expansions: 20000
time_limit: 0             # [s] of wall clock besides the expansions; 0: none (a plan from its inputs alone)
