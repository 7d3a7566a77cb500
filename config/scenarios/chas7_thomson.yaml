description: 7-body closed hub-and-spoke, Thomson spin SR 8.123 (figs 5.68-5.69)
extends: tethers_lp40
formation: {topology: closed_hub_and_spoke, bodies: 6, mass_kg: 25.0, hub_mass_kg: 300.0}
initial_conditions: {setup: thomson, cone_angle_deg: 0.0, spin_rate_ratio: 8.123}
integrator: {dt_s: 0.5}
