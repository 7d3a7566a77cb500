description: prograde L-P cone 140 deg on tethers; mirrors the baseline (section 5.9.4, figs 5.80-5.81)
extends: tethers_lp40
initial_conditions: {cone_angle_deg: 140.0}
