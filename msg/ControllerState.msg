# What the controller is doing, published on ~state every control cycle while it has a task;
# latched, so the last message (e.g. phase "reached") stays available.
Header header                 # stamp: the control cycle; frame_id: the map frame
string mode                   # ~mode in charge of the task: tracking | point_to_point | lyapunov
string phase                  # idle | turn_to_start | tracking | approach | align | reached | no_pose | braking
bool driving_backwards        # the point-to-point law drives in reverse (goal behind)
# Point-to-point error to the current goal (SPEC 4.1), of the reversed robot when backwards.
float64 rho                   # distance [m]
float64 alpha                 # bearing of the goal relative to the driving heading [rad]
float64 beta                  # heading still to turn after arrival [rad]
# Tracking error to the reference robot in the robot frame (SPEC 4.3).
float64 e1                    # along the heading, + = ahead of the reference [m]
float64 e2                    # across, + = left of the reference [m]
float64 e3                    # theta - theta_r [rad]
# The reference robot (tracking phases).
float64 reference_x           # [m]
float64 reference_y           # [m]
float64 reference_theta       # [rad]
float64 reference_v           # v_r [m/s]
float64 reference_omega       # omega_r [rad/s]
# The command sent on cmd_vel.
float64 v                     # [m/s]
float64 omega                 # [rad/s]
bool goal_reached             # the task's goal is reached within the tolerances
# Progress of the task (appended for the move_base server). Tracking phases: along the
# trajectory from the reference robot to its end, at the trajectory's own timing; approach and
# align (and the point modes): the distance to the current point goal, time 0 (the final
# settling is not timed); idle and reached: 0.
float64 distance_remaining    # [m]
float64 time_remaining        # [s]
time trajectory_stamp         # header.stamp of the /trajectory of the task (zero: a ~goal)
# The trajectory being tracked (phases turn_to_start and tracking; else zero): its start_time
# as received on /trajectory, and the time along it of the reference robot. start_time +
# trajectory_clock falls behind the stamp by the turn in place before the start, a late
# reception and the obstacle check's slow-downs; trajectory_generator hands a new plan over
# from the reference's state at this clock.
time trajectory_start
float64 trajectory_clock      # [s]
# Trajectory seconds per second the clock runs at now, in [0, 1]: 1 at the trajectory's own
# timing, lower while the obstacle check slows the reference, 0 while it holds it.
float64 trajectory_clock_rate
