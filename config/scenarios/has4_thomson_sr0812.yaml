description: has4 Thomson spin slowed tenfold to SR 0.812, just outside the Kumar range (figs 5.52-5.53)
extends: has4_thomson
initial_conditions: {spin_rate_ratio: 0.812}
