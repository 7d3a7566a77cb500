description: Sabol's projected circular formation from L-P, cone 63.435 deg, free flight (section 5.3.1)
extends: free_flight_lp40
initial_conditions: {cone_angle_deg: 63.435}
