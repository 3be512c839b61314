# contact_planner: see `contact_planner --help` for every key and its default.
task_dir: ../tasks
time_limit: 30
stance:
  singular_joints: [l_knee, r_knee]
