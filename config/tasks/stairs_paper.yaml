# The paper's experiment (Sec. VII, Fig. 8) on config/scenes/stairs_paper.yaml: the feet side by
# side on each of the three 0.05 m steps, the left hand on the handrail.
scene: stairs_paper
footsteps:
  - {foot: left,  position: [0.36,  0.095, 0.05]}
  - {foot: right, position: [0.36, -0.095, 0.05]}
  - {foot: left,  position: [0.58,  0.095, 0.10]}
  - {foot: right, position: [0.58, -0.095, 0.10]}
  - {foot: left,  position: [0.80,  0.095, 0.15]}
  - {foot: right, position: [0.80, -0.095, 0.15]}
hands:
  - {end_effector: l_grasp, along: handrail, x: [0.20, 0.64, 1.08]}
