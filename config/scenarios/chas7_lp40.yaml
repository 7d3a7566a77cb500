description: chas7 in L-P conditions, cone 40 deg, SR -1.532 (figs 5.72-5.73)
extends: chas7_thomson
initial_conditions: {setup: likins_pringle, cone_angle_deg: 40.0, spin_rate_ratio: null}
duration: 100000.0
