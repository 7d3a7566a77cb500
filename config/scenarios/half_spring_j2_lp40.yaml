description: thrusters as half-springs with J2 (section 6.1.4), F_t 2 N, Q_d 0.1 m, 1 s step (figs 6.8-6.9)
extends: half_spring_baseline_lp40
perturbations: {j2: true}
