description: full springs at the unstable L-P cone 60 deg; orientation diverges (figs 5.25-5.26)
extends: full_springs_lp40
initial_conditions: {cone_angle_deg: 60.0}
