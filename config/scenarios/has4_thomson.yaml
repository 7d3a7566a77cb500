description: 4-body hub-and-spoke, Thomson spin SR 8.123 in the orbit plane (figs 5.49-5.51)
extends: tethers_lp40
formation: {topology: hub_and_spoke, bodies: 3, mass_kg: 25.0, hub_mass_kg: 300.0}
initial_conditions: {setup: thomson, cone_angle_deg: 0.0, spin_rate_ratio: 8.123}
integrator: {dt_s: 0.5}
duration: 100000.0
