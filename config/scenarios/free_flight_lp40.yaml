description: 3 free-flying bodies from L-P initial conditions, cone 40 deg (figs 5.14-5.16)
extends: tethers_lp40
tether: {model: none}
