description: 3-body ring on full (two-sided) springs, L-P cone 40 deg (figs 5.22-5.24)
extends: tethers_lp40
tether: {model: full_spring}
