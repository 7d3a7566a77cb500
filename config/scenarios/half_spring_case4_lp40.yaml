description: thrusters as half-springs, table 6.1 case 4, F_t 2 N, Q_d 0.5 m, 0.1 s step (fig 6.7)
extends: half_spring_lp40
control:
  controllers:
    - {law: thruster_half_spring, thrust_n: 2.0, deadband_m: 0.5}
