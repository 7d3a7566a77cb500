description: rigid disk of section 6.3.4 (C 2e10, A 1e10 kg m^2), SR -2.4, theta 45 deg, 1.1 DU, held on its cone by the precession-torque law at a 2 s control interval, 3 orbits
model: rigid_body
orbit: {radius_du: 1.1}
rigid_body: {A_kg_m2: 1.0e10, C_kg_m2: 2.0e10, cone_angle_deg: 45.0, spin_ratio: -2.4}
perturbations: {gravity_gradient: true, required_precession_torque: false}
integrator: {method: DOP853, rtol: 1.0e-10, atol: 1.0e-12}
control:
  dt_s: 2.0
  controllers:
    - {law: precession_torque, disk_radius_m: 5774.0, disk_mass_kg: 600.0}
duration_orbits: 3
output_dt_s: 2.0
