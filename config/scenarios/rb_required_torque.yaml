description: "Rigid oblate body (A, C = 25, 50), SR = -4, theta = 45 deg, driven by the precession torque of eq 6.14 in place of gravity gradient, 3 orbits (section 6.3.2, figs 6.23-6.24)"
model: rigid_body
orbit: {altitude_m: 3.0e+6}
rigid_body:
  A_kg_m2: 25
  C_kg_m2: 50
  cone_angle_deg: 45
  phi0_deg: 0
  psi0_deg: 0
  spin_ratio: -4.0
perturbations: {gravity_gradient: false, required_precession_torque: true}
integrator: {method: DOP853, rtol: 1.0e-10, atol: 1.0e-12}
duration_orbits: 3
output_dt_s: 10
