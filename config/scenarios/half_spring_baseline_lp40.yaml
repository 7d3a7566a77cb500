description: thrusters as half-springs as published (section 6.1.2), F_t 2 N, Q_d 0.1 m, 1 s step, 10,000 s
extends: half_spring_lp40
integrator: {dt_s: 1.0}
control: {dt_s: 1.0}
