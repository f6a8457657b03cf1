# controller: the control laws of SPEC 4 and their sequencing. Speed limits (max_linear_speed,
# max_angular_speed, max_wheel_speed) come from config/robot.yaml. Units: SI, angles in radians.
mode: tracking              # tracking | point_to_point | lyapunov; re-read at each new task
rate: 50.0                  # control rate [Hz]
# point_to_point (SPEC 4.1): v = k_rho rho, omega = k_alpha alpha + k_beta beta. The node refuses
# to start unless k_rho > 0, k_beta < 0 and k_alpha - k_rho > 0 (the stability conditions).
k_rho: 1.0                  # [1/s]
k_alpha: 3.0                # [1/s]
k_beta: -1.0                # [1/s]
# lyapunov (SPEC 4.2): v = k_v rho cos(alpha), omega = k_omega alpha + k_v cos(alpha) sin(alpha).
k_v: 1.0                    # [1/s], > 0
k_omega: 3.0                # [1/s], > 0
# tracking (SPEC 4.3): u1 = -k1 e1, u2 = -k4 v_r sinc(e3) e2 - k3 e3.
k1: 2.0                     # [1/s], > 0
k3: 4.0                     # [1/s], > 0
k4: 10.0                    # [1/m^2], > 0
# Goal reached (zero cmd_vel, latched "reached" on ~state) within both tolerances.
xy_tolerance: 0.02          # [m]
yaw_tolerance: 0.03         # [rad]
reverse_hysteresis: 0.2     # band around |alpha| = pi/2 in which the driving direction is kept [rad]
start_turn_threshold: 0.5   # turn in place before tracking when the heading is off by more [rad]
waypoint_tolerance: 0.1     # point modes on a /trajectory: its waypoints count as passed within [m]
max_linear_acceleration: 1.0   # [m/s^2], 0 = unlimited
max_angular_acceleration: 4.0  # [rad/s^2], 0 = unlimited
tick_offset: 0.005          # ticks at k / rate + this [s]: between the driver's 100 Hz ticks (same order in every run)
pose_timeout: 0.5           # a pose whose map -> odom or odom -> base_link is older than this stops the robot [s]
max_trajectory_age: 1.0     # a /trajectory starting further from now (or a repeat) is refused: a latched one never replays [s]
map_frame: map
odom_frame: odom            # the pose: the latest map -> odom times the latest odom -> base_link
base_frame: base_link
# Unplanned obstacles (tracking mode, /scan): the robot's disc is swept along the next stretch of
# the trajectory. A scan point blocks it when the static /map does not explain it (no wall within
# obstacle_map_tolerance) and it lies within robot_radius + obstacle_corridor_margin, or, wall or
# not, within robot_radius (contact). The reference then brakes on the stopping curve, stops
# obstacle_stop_distance before contact, waits, and resumes the same trajectory (re-timed) when
# the way is free again. No /scan ever received: no check.
obstacle_check: true           # false: ignore /scan
obstacle_deceleration: 0.5     # braking for obstacles [m/s^2], <= max_linear_acceleration
obstacle_latency: 0.2          # scan period + control period + actuator lag [s]
obstacle_stop_distance: 0.05   # the reference stops this far before contact [m]
obstacle_corridor_margin: 0.02 # added to robot_radius for points the map does not explain [m]
obstacle_map_tolerance: 0.1    # a point this near a /map wall is that wall [m]
obstacle_resume_distance: 0.1  # after a stop, drive on once this much more path is free [m]
obstacle_sample_time: 0.02     # time step of the swept-disc check along the trajectory [s]
occupied_threshold: 65         # /map cells >= this are walls
replan_timeout: 5.0            # stopped this long: ~obstacle_state "blocked" [s]
scan_timeout: 0.5              # a scan older than this (after the first) holds the robot [s]
