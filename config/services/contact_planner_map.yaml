# contact_planner on what the robot perceives (config/launch/e2e.yaml): SURFACE_MAP's surfaces
# are the terrain, the handrail comes from SCENE as a known affordance. See map_terrain.hpp.
task_dir: ../tasks
time_limit: 60
terrain: map
# perceived planes are within about a centimetre: a sole this close to one stands on it
feet: {surface_tolerance: 0.01}
map: {friction: 0.7, floor_thickness: 0.1, min_observations: 2, affordances: [handrail]}
stance:
  singular_joints: [l_knee, r_knee]
