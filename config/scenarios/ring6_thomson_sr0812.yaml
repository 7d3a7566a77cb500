description: ring6 Thomson spin slowed tenfold to SR 0.812, just outside the Kumar range (figs 5.61-5.63)
extends: ring6_thomson
initial_conditions: {spin_rate_ratio: 0.812}
