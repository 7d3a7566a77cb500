description: 6-body ring, Thomson spin SR 8.123 in the orbit plane (figs 5.59-5.60)
extends: tethers_lp40
formation: {topology: ring, bodies: 6}
initial_conditions: {setup: thomson, cone_angle_deg: 0.0, spin_rate_ratio: 8.123}
integrator: {dt_s: 0.5}
