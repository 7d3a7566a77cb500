description: 3-body ring on massless elastic tethers, L-P cone 40 deg, 1.1 DU (baseline, figs 5.27-5.28)
model: formation
formation: {topology: ring, bodies: 3, mass_kg: 200.0}
tether: {model: tension_only, stiffness: 20.0, damping_n_s_per_m: 0.05, unstretched_length_m: 10000.0}
orbit: {radius_du: 1.1}
initial_conditions: {setup: likins_pringle, cone_angle_deg: 40.0}
perturbations: {j2: false}
integrator: {method: rk4, dt_s: 1.0}
duration: 10000.0
