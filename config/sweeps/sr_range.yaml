description: SR range against cone angle, the cone-angle by spin-rate grid of fig 5.82 (3-body ring)
scenario: tethers_lp40
set:
  initial_conditions.setup: likins_pringle   # spun at the given SR, not the L-P one
  fidelity.damper_law: seed_code             # the damper of listing F.3, which the dissertation's runs had
  duration: 36000.0                          # ~6.2 orbits at 1.1 DU
grid:
  initial_conditions.cone_angle_deg: {start: 0.0, stop: 180.0, step: 5.0}
  initial_conditions.spin_rate_ratio: {start: -3.5, stop: 3.5, num: 40}
criterion: {startup_s: 3000.0, max_deviation: 0.01}
boundaries: {refine_rounds: 2, refine_points: 7}
