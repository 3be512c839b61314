# whole_body_ctrl: see `whole_body_ctrl --help` for every key and its default.
feet: [l_sole, r_sole]
grasp_target: handrail
max_state_age: 0.005   # [s]
max_com_error: 0.05    # [m] -> HOLD
# The demo balances and plans; executing the stairs plan in closed loop is still open (issue #6):
# the first reach of the hand to the rail destabilises the robot in simulation.
follow_plans: false
