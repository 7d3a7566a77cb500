description: thrusters as half-springs, table 6.1 case 1, F_t 20 N, Q_d 1 m, 1 s step (fig 6.3)
extends: half_spring_baseline_lp40
control:
  controllers:
    - {law: thruster_half_spring, thrust_n: 20.0, deadband_m: 1.0}
