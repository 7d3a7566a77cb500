description: baseline tethers shortened to rho_o = 1 km (section 5.5.4, fig 5.41)
extends: tethers_lp40
tether: {unstretched_length_m: 1000.0}
