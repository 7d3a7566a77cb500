description: "Torque-free semi-rigid prolate body, phi_dot = 0.2, psi_dot = 0.5 rad/s; energy falls to a flat spin (section 4.4.1, figs 4.16-4.21)"
model: semi_rigid_body
orbit: {altitude_m: 3.0e+6}
rigid_body:
  A_kg_m2: 50
  C_kg_m2: 10
  cone_angle_deg: 45
  phi0_deg: 0
  psi0_deg: 0
  euler_rates_rad_s: [0.2, 0.0, 0.5]
  rotors: {D: 1.0, J: 1.0e-4, mu_d: 0.5, sigma0_rad_s: [0.0, 0.0, 0.0]}
perturbations: {gravity_gradient: false, required_precession_torque: false}
integrator: {method: DOP853, rtol: 1.0e-11, atol: 1.0e-13}
duration: 1000
output_dt_s: 1
