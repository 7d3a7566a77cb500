description: model check of section 5.3, in-plane spin alpha_dot 5 deg/s from rho(0) 10.5 km (figs 5.11-5.12)
extends: tethers_lp40
initial_conditions: {setup: generalized, cone_angle_deg: 0.0, alpha_deg: 75.0, alpha_rate_deg_s: 5.0,
                     rho_m: 10500.0}
integrator: {dt_s: 0.1}
duration: 400.0
