description: thrusters as half-springs, table 6.1 case 2, F_t 200 N, Q_d 10 m, 1 s step (fig 6.4)
extends: half_spring_baseline_lp40
control:
  controllers:
    - {law: thruster_half_spring, thrust_n: 200.0, deadband_m: 10.0}
