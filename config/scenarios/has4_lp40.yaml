description: has4 in L-P conditions, cone 40 deg, SR -1.532 (figs 5.54-5.55)
extends: has4_thomson
initial_conditions: {setup: likins_pringle, cone_angle_deg: 40.0, spin_rate_ratio: null}
duration: 10000.0
