description: constant-tension reels, T_thd 200 N, rr_in = rr_out = 1 m/s, 1 s control interval (section 6.4)
extends: tethers_lp40
control:
  dt_s: 1.0
  controllers:
    - {law: constant_tension, tension_threshold_n: 200.0, reel_in_rate_m_s: 1.0, reel_out_rate_m_s: 1.0}
