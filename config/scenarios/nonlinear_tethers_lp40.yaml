description: quadratic tethers K (rho - rho_o)^2, K = 20 kg/s^2/km = 0.02 N/m^2 (eq 5.80, figs 5.31-5.32)
extends: tethers_lp40
tether: {model: quadratic, stiffness: 0.02}
