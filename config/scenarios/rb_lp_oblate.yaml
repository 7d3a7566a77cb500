description: "Rigid oblate body (A, C = 10, 50) in its conical Likins-Pringle equilibrium, theta = 45 deg, 3,000 km orbit, 10 orbits (section 4.2.2, figs 4.11-4.12, 4.14)"
model: rigid_body
orbit: {altitude_m: 3.0e+6}
rigid_body:
  A_kg_m2: 10
  C_kg_m2: 50
  cone_angle_deg: 45
  phi0_deg: 0
  psi0_deg: 0
  spin_ratio: likins_pringle
perturbations: {gravity_gradient: true, required_precession_torque: false}
integrator: {method: DOP853, rtol: 1.0e-10, atol: 1.0e-12}
duration: 90000
output_dt_s: 10
