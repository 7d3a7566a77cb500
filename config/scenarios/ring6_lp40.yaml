description: ring6 in L-P conditions, cone 40 deg, SR -1.532 (figs 5.64-5.66)
extends: ring6_thomson
initial_conditions: {setup: likins_pringle, cone_angle_deg: 40.0, spin_rate_ratio: null}
duration: 10000.0
