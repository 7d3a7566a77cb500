description: chas7 Thomson spin slowed tenfold to SR 0.812, just outside the Kumar range (figs 5.70-5.71)
extends: chas7_thomson
initial_conditions: {spin_rate_ratio: 0.812}
