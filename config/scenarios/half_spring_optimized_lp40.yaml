description: 'thrusters as half-springs, "optimized" tethers of table 6.2 (K_s 0.2, mu_d 0.5, 6.6 DU) with J2, 100,000 s (section 6.1.5)'
extends: half_spring_j2_lp40
tether: {stiffness: 0.2, damping_n_s_per_m: 0.5}
orbit: {radius_du: 6.6}
duration: 100000.0
