# The building stairs of stairs_building.yaml (0.15 m risers, 0.28 m treads, 1.0 m wide, a
# handrail 0.9 m above the step noses on the left) approached from 1 m before the first riser:
# the end-to-end demo's scene (config/launch/e2e.yaml), where the robot sees the stairs as it
# goes. The neck is pitched 0.25 rad down so that the head camera sees the ground in front of
# the feet as well as the first steps; the upper steps come into view on the way.
name: stairs_building_approach
robot:
  base_position: [-0.75, 0, 0]
  joints: {neck_pitch: 0.25, l_hip_pitch: -0.15, l_knee: 0.3, l_ankle_pitch: -0.15,
           r_hip_pitch: -0.15, r_knee: 0.3, r_ankle_pitch: -0.15,
           l_elbow: -0.3, r_elbow: -0.3}
  stand_on: [l_sole, r_sole]
shapes:
  - {name: ground, type: box, position: [0, 0, -0.05], size: [20, 20, 0.1], friction: 0.8}
  - {name: step_1, type: box, position: [0.39, 0, 0.075], size: [0.28, 1.0, 0.15], friction: 0.8}
  - {name: step_2, type: box, position: [0.67, 0, 0.15], size: [0.28, 1.0, 0.30], friction: 0.8}
  - {name: step_3, type: box, position: [0.95, 0, 0.225], size: [0.28, 1.0, 0.45], friction: 0.8}
  - {name: landing, type: box, position: [1.59, 0, 0.30], size: [1.0, 1.0, 0.60], friction: 0.8}
  # rail from (0.0, 0.55, 0.9) to (1.09, 0.55, 1.48): length 1.23 m, pitched by atan(0.15/0.28)
  - {name: handrail, type: cylinder, position: [0.545, 0.55, 1.19], orientation: [0.8580, 0, 0.5137, 0],
     radius: 0.02, length: 1.23, friction: 0.8, graspable: true}
