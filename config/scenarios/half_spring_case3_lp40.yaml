description: thrusters as half-springs, table 6.1 case 3, F_t 0.2 N, Q_d 0.1 m, 1 s step (figs 6.5-6.6)
extends: half_spring_baseline_lp40
control:
  controllers:
    - {law: thruster_half_spring, thrust_n: 0.2, deadband_m: 0.1}
