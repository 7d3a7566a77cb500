description: all three bodies on body 1's free-flight L-P ellipse, cone 40 deg, 100,000 s (section 6.2.1, figs 6.13-6.14)
extends: free_flight_lp40
initial_conditions: {setup: single_satellite_ellipse}
duration: 100000.0
integrator: {dt_s: 5.0}
