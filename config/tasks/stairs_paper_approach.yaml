# The end-to-end demo on config/scenes/stairs_paper_approach.yaml: the goal stance on the top
# step, and the left hand's candidates on the handrail (as in stairs_paper.yaml). The footsteps
# are step_planner's, on the surfaces surface_mapper perceives.
scene: stairs_paper_approach
hands:
  - {end_effector: l_grasp, along: handrail, x: [0.20, 0.64, 1.08]}
goal: {position: [0.80, 0, 0.15], yaw: 0}
