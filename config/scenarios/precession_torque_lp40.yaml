description: 3-body ring on tethers spun off the L-P curve (SR -2.4, cone 45 deg, table 6.5), held on its cone by the precession-torque law as equivalent forces on the bodies, 1 s control interval (section 6.3)
extends: tethers_lp40
initial_conditions: {cone_angle_deg: 45.0, spin_rate_ratio: -2.4}
control:
  dt_s: 1.0
  controllers:
    - {law: precession_torque}
