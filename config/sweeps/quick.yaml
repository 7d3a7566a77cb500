description: small and quick, for tests and trying the tool - Kumar range at beta = 0, coarse and short
scenario: tethers_lp40
set:
  initial_conditions.setup: thomson
  initial_conditions.cone_angle_deg: 0.0
  fidelity.damper_law: seed_code
  duration: 12000.0
grid:
  initial_conditions.spin_rate_ratio: [-3.5, -3.0, -2.0, -1.0, 0.0, 1.0, 1.5]
criterion: {startup_s: 3000.0, max_deviation: 0.01}
