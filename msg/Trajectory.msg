# A timed C2 cubic spline through the plan's waypoints (SPEC §3), exact: the controller
# evaluates the same polynomials the generator solved for. An empty trajectory (no segments)
# cancels the previous one: the controller stops the robot.
#
# Segment i (0-based) covers t in [start_time + knot_times[i], start_time + knot_times[i+1]].
# Its polynomials are written in the segment's local time s = t - (start_time + knot_times[i]):
#   x(s) = x_coefficients[4i] s^3 + x_coefficients[4i+1] s^2 + x_coefficients[4i+2] s + x_coefficients[4i+3]
# and likewise y (local time keeps the coefficients well conditioned on long trajectories).
Header header             # frame_id: the plan's frame (map)
time start_time           # absolute time of knot_times[0]
float64[] knot_times      # t_0 = 0 < t_1 < ... < t_n, relative to start_time [s]; n + 1 entries
float64[] x_coefficients  # 4 n entries: a, b, c, d of each segment [m/s^3, m/s^2, m/s, m]
float64[] y_coefficients  # 4 n entries, as x
float64 final_heading     # heading to settle at the end (the goal's yaw) [rad]
