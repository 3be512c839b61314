# viewer: the page on http://BIND:PORT/ (scripts/mc view prints it).
bind: 127.0.0.1           # this machine only; 0.0.0.0 serves every interface (anyone on the network sees the robot)
port: 8765
max_state_rate: 60        # [Hz] robot states per browser at most (the newest; a slow browser skips states)
status_period: 0.5        # [s]
plan_points: 600          # CoM path points of a plan sent at most
plan_stances: 40          # stance ghosts of a plan sent at most
