# contact_planner on what the robot perceives (config/launch/e2e.yaml): SURFACE_MAP's surfaces
# are the terrain, the handrail comes from SCENE as a known affordance (a graspable shape). See
# map_terrain.hpp.
task_dir: ../tasks
time_limit: 60
terrain: map
# perceived planes are within about a centimetre: a sole this close to one stands on it
feet: {surface_tolerance: 0.01}
map: {friction: 0.7, floor_thickness: 0.1}
stance:
  singular_joints: [l_knee, r_knee]
# A rail point at most about 0.35 m ahead of the shoulder (TORO's arm is ~0.6 m, the rail 0.35 m
# beside and below the shoulder): with the rail 0.55 m to the side of the feet, 0.7 m horizontally
# from their midpoint. The default 0.85 let the hand take the rail 0.6 m ahead of feet on the
# first tread, and the stance IK leaned the torso into the rail (7 of 9 failed plans of a run).
hands: {reach: 0.7}
