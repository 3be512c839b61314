# A 15 degree ramp ahead of the robot, rising along +x (for slopes, friction limits and the
# planner's infeasible-stance tests).
name: ramp
robot:
  joints: {l_hip_pitch: -0.15, l_knee: 0.3, l_ankle_pitch: -0.15,
           r_hip_pitch: -0.15, r_knee: 0.3, r_ankle_pitch: -0.15,
           l_elbow: -0.3, r_elbow: -0.3}
  stand_on: [l_sole, r_sole]
shapes:
  - {name: ground, type: box, position: [0, 0, -0.05], size: [20, 20, 0.1], friction: 0.8}
  # 1.2 m long, turned by -15 deg about y: its top rises from x = 0.45 to x = 1.6
  - {name: ramp, type: box, position: [1.03, 0, 0.107], orientation: [0.9914449, 0, -0.1305262, 0],
     size: [1.2, 1.0, 0.1], friction: 0.8}
