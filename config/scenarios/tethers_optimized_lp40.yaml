description: '"optimized" tethers of table 5.3: K_s 0.2, mu_d 0.5, 6.6 DU, rho_o 10 km, 100,000 s'
extends: tethers_lp40
tether: {stiffness: 0.2, damping_n_s_per_m: 0.5}
orbit: {radius_du: 6.6}
integrator: {dt_s: 5.0}
duration: 100000.0
