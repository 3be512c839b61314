# whole_body_ctrl: see `whole_body_ctrl --help` for every key and its default.
feet: [l_sole, r_sole]
grasp_target: handrail
max_state_age: 0.005   # [s]
max_com_error: 0.05    # [m] -> HOLD
follow_plans: true     # execute the WHOLE_BODY_PLANs of contact_planner
