description: "Rigid prolate body (A, C = 50, 10) in its conical Likins-Pringle equilibrium, theta = 45 deg, 3,000 km orbit, 10 orbits (section 4.2.2, figs 4.8-4.10, 4.13)"
model: rigid_body
orbit: {altitude_m: 3.0e+6}
rigid_body:
  A_kg_m2: 50
  C_kg_m2: 10
  cone_angle_deg: 45
  phi0_deg: 0
  psi0_deg: 0
  spin_ratio: likins_pringle
perturbations: {gravity_gradient: true, required_precession_torque: false}
integrator: {method: DOP853, rtol: 1.0e-10, atol: 1.0e-12}
duration: 90000
output_dt_s: 10
