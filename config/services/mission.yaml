# mission: a goal stance to the robot standing there, over what it sees (services/mission).
goal_tolerance: 0.12      # [m]
steps_per_segment: 4      # footsteps executed before the next look and plan
map_settle: 1.0           # [s] of state time for the map after each stance
answer_timeout: 180       # [s] wall time a planner may take
