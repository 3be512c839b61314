# The paper's stairs of stairs_paper.yaml (three 0.05 m steps, 0.22 m deep, 0.70 m wide, the rail
# 0.75 m to the left at 1.2 m) approached from 1 m before the first riser: the end-to-end demo on
# them (`scripts/mc demo --e2e --scene stairs_paper_approach`). The neck is pitched 0.25 rad down
# as in stairs_building_approach.yaml, so that the camera sees the ground ahead and the first steps.
name: stairs_paper_approach
robot:
  base_position: [-0.75, 0, 0]
  joints: {neck_pitch: 0.25, l_hip_pitch: -0.15, l_knee: 0.3, l_ankle_pitch: -0.15,
           r_hip_pitch: -0.15, r_knee: 0.3, r_ankle_pitch: -0.15,
           l_elbow: -0.3, r_elbow: -0.3}
  stand_on: [l_sole, r_sole]
shapes:
  - {name: ground, type: box, position: [0, 0, -0.05], size: [20, 20, 0.1], friction: 0.8}
  - {name: step_1, type: box, position: [0.36, 0, 0.025], size: [0.22, 0.70, 0.05], friction: 0.8}
  - {name: step_2, type: box, position: [0.58, 0, 0.05], size: [0.22, 0.70, 0.10], friction: 0.8}
  - {name: step_3, type: box, position: [0.80, 0, 0.075], size: [0.22, 0.70, 0.15], friction: 0.8}
  # horizontal rail along x (cylinder axis = local z, turned by 90 deg about y)
  - {name: handrail, type: cylinder, position: [0.45, 0.75, 1.2], orientation: [0.7071068, 0, 0.7071068, 0],
     radius: 0.02, length: 1.6, friction: 0.8, graspable: true}
  - {name: rail_post_start, type: box, position: [-0.3, 0.75, 0.59], size: [0.04, 0.04, 1.18], friction: 0.8}
  - {name: rail_post_end, type: box, position: [1.2, 0.75, 0.59], size: [0.04, 0.04, 1.18], friction: 0.8}
