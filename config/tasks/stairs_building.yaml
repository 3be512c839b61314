# Building stairs on config/scenes/stairs_building.yaml: 0.15 m risers, 0.28 m treads, the left
# hand on the rising handrail.
scene: stairs_building
footsteps:
  - {foot: left,  position: [0.39,  0.095, 0.15]}
  - {foot: right, position: [0.39, -0.095, 0.15]}
  - {foot: left,  position: [0.67,  0.095, 0.30]}
  - {foot: right, position: [0.67, -0.095, 0.30]}
  - {foot: left,  position: [0.95,  0.095, 0.45]}
  - {foot: right, position: [0.95, -0.095, 0.45]}
hands:
  - {end_effector: l_grasp, along: handrail, x: [0.20, 0.60, 1.00]}
