description: "Torque-free rigid oblate body, phi_dot = 0.2, psi_dot = 0.5 rad/s; free precession, H fixed (section 4.2.1)"
model: rigid_body
orbit: {altitude_m: 3.0e+6}
rigid_body:
  A_kg_m2: 10
  C_kg_m2: 50
  cone_angle_deg: 45
  phi0_deg: 0
  psi0_deg: 0
  euler_rates_rad_s: [0.2, 0.0, 0.5]
perturbations: {gravity_gradient: false, required_precession_torque: false}
integrator: {method: DOP853, rtol: 1.0e-11, atol: 1.0e-13}
duration: 200
output_dt_s: 0.1
