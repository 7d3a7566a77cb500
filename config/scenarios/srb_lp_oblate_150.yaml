description: "Semi-rigid oblate body started on Likins-Pringle, 150 orbits, sweeps of the whole record and of orbits 140-150 (section 4.4.3, fig 4.32)"
model: semi_rigid_body
orbit: {altitude_m: 3.0e+6}
rigid_body:
  A_kg_m2: 10
  C_kg_m2: 50
  cone_angle_deg: 45
  phi0_deg: 0
  psi0_deg: 0
  spin_ratio: likins_pringle
  rotors: {D: 1.0, J: 1.0e-4, mu_d: 0.5, sigma0_rad_s: [0.0, 0.0, 0.0]}
perturbations: {gravity_gradient: true, required_precession_torque: false}
# The rotor modes (-0.55 1/s) bound any explicit method's step near 10 s: DOP853 needs ~22 s
# for this run, LSODA (switching to BDF) ~2 s, with sweeps equal to 1e-5 deg.
integrator: {method: LSODA, rtol: 1.0e-10, atol: 1.0e-12}
duration_orbits: 150
output_dt_s: 10
metrics: {window_orbits: [140, 150]}
