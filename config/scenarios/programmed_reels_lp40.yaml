description: programmed reels on full springs, single-satellite ellipse at cone 40 deg, with J2 (section 6.2.3, figs 6.15-6.16)
extends: full_springs_lp40
initial_conditions: {setup: single_satellite_ellipse}
perturbations: {j2: true}
control:
  dt_s: 1.0
  controllers:
    - {law: programmed_reels, profile: free_flight, deadband_m: 0.01}
