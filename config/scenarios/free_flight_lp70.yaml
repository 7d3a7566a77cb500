description: 3 free-flying bodies from L-P initial conditions, cone 70 deg (figs 5.18-5.20)
extends: free_flight_lp40
initial_conditions: {cone_angle_deg: 70.0}
