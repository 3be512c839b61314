# The end-to-end demo on config/scenes/stairs_building_approach.yaml: the goal stance on the
# landing, and the left hand's candidates on the handrail (the paper placed hands by hand). The
# footsteps are step_planner's, on the surfaces surface_mapper perceives.
scene: stairs_building_approach
hands:
  - {end_effector: l_grasp, along: handrail, x: [0.20, 0.60, 1.00]}
goal: {position: [1.35, 0, 0.6], yaw: 0}
