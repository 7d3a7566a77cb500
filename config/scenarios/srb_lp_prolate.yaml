description: "Semi-rigid prolate body (three damped rotors) started on Likins-Pringle, 10 orbits (section 4.4.2, figs 4.26-4.28)"
model: semi_rigid_body
orbit: {altitude_m: 3.0e+6}
rigid_body:
  A_kg_m2: 50
  C_kg_m2: 10
  cone_angle_deg: 45
  phi0_deg: 0
  psi0_deg: 0
  spin_ratio: likins_pringle
  rotors: {D: 1.0, J: 1.0e-4, mu_d: 0.5, sigma0_rad_s: [0.0, 0.0, 0.0]}
perturbations: {gravity_gradient: true, required_precession_torque: false}
integrator: {method: DOP853, rtol: 1.0e-10, atol: 1.0e-12}
duration: 90000
output_dt_s: 10
