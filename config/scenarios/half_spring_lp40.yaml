description: thrusters as half-springs, F_t 2 N, Q_d 0.1 m, 0.1 s control interval, 10,000 s (section 6.1)
extends: tethers_lp40
integrator: {dt_s: 0.1}
control:
  dt_s: 0.1
  controllers:
    - {law: thruster_half_spring, thrust_n: 2.0, deadband_m: 0.1}
