description: baseline tethers with damping mu_d = 0.5 kg/s (section 5.5.2, figs 5.37-5.38)
extends: tethers_lp40
tether: {damping_n_s_per_m: 0.5}
