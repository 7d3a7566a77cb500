description: baseline tethers with stiffness K_s = 2000.0 N/m (section 5.5.1)
extends: tethers_lp40
tether: {stiffness: 2000.0}
