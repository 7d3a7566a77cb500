description: Kumar range at beta = 0 (Thomson spin in the orbit plane), sections 2.1.3, 5.3.4, 5.9.5
scenario: tethers_lp40
set:
  initial_conditions.setup: thomson
  initial_conditions.cone_angle_deg: 0.0
  fidelity.damper_law: seed_code      # the damper of listing F.3, which the dissertation's runs had
  duration: 36000.0                   # ~6.2 orbits at 1.1 DU
grid:
  initial_conditions.spin_rate_ratio: {start: -4.0, stop: 2.0, num: 61}
criterion: {startup_s: 3000.0, max_deviation: 0.01}
boundaries: {refine_rounds: 2, refine_points: 7}
