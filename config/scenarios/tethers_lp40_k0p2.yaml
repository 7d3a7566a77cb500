description: baseline tethers with stiffness K_s = 0.2 N/m (section 5.5.1)
extends: tethers_lp40
tether: {stiffness: 0.2}
