description: baseline tethers with stiffness K_s = 200.0 N/m (section 5.5.1)
extends: tethers_lp40
tether: {stiffness: 200.0}
