description: baseline tethers with stiffness K_s = 2.0 N/m (section 5.5.1)
extends: tethers_lp40
tether: {stiffness: 2.0}
