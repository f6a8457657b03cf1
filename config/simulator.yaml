# simulator: the simulated robot (motors, encoders, unicycle, collisions) and its clock.
# The robot's geometry comes from config/robot.yaml. Units: SI, angles in radians.
mode: motors            # motors: /wheel_cmd drives the DC motor models (motor_driver needed);
                        # ideal: /cmd_vel is integrated directly, held to robot.yaml's speed
                        # limits (no motors, no driver; the simulator then also publishes
                        # /odom, odom -> base_link, /joint_states)
                        # wheels: the wheels turn elsewhere (a motor board, the robot's own
                        # driver); their true angles on true_wheel_states move the robot, and the
                        # simulator is the rest of the world (pose, map -> odom, /scan, collisions)
x: 0.0                  # initial pose in the map frame [m] (sim.launch sets it from its args)
y: 0.0                  # [m]
theta: 0.0              # [rad]
physics_rate: 400.0     # physics steps per simulated second [Hz], >= 200
wheel_state_rate: 200.0 # /wheel_states (encoders) [Hz]
ground_truth_rate: 50.0 # ~ground_truth and ~collision [Hz]
trail_rate: 2.0         # ~trail (nav_msgs/Path of the true poses) [Hz]
trail_spacing: 0.02     # distance between trail poses [m]
trail_max_poses: 4000   # beyond this the older half is decimated (every second pose goes):
                        # the trail and each ~trail message stay bounded (about 300 kB)
real_time_factor: 1.0   # simulated seconds per wall second; needs /use_sim_time (then /clock)
wheel_cmd_timeout: 0.25 # no /wheel_cmd for this long -> 0 V, as a motor board's watchdog [s]
                        # (the driver sends at its rate, 100 Hz; as its encoder_timeout)
cmd_timeout: 0.5        # ideal mode: no /cmd_vel for this long -> stop [s]
lockstep_lead: 0.01     # motors mode with /use_sim_time: the clock runs at most this far ahead
                        # of the last /wheel_cmd's stamp, so a real_time_factor the machine
                        # cannot sustain runs slower with the same result [s], >= 0; 0: off.
                        # The driver's period: the clock stops at each of its ticks until answered
controller_lockstep_lead: 0.02  # the same for the controller's ~tick (its period, 50 Hz) [s],
                                # >= 0; 0: the clock does not wait for it
# DC motor of each wheel: tau * w_dot = K * u - w, |u| <= max_voltage.
motor_gain: 1.5          # K [rad/s per V]: 18 rad/s no-load speed at 12 V
motor_time_constant: 0.1 # tau [s]
max_voltage: 12.0        # supply [V]
# Encoders and noise.
ticks_per_revolution: 4096  # quantisation of the reported wheel angle; 0 = none
encoder_noise: 0.005        # random-walk error of the counted angle [rad per sqrt(rad) turned]
velocity_noise: 0.0         # Gaussian noise on the reported wheel speeds [rad/s]
seed: 1                     # noise seed (runs repeat exactly)
occupied_threshold: 65      # /map cells >= this are walls (robot_radius disc against them)
# Laser scanner (/scan, sensor_msgs/LaserScan): rays cast against the /map walls and the
# unplanned obstacles. Beams spread evenly over the field of view, centred on laser_link's x.
laser_fov: 6.283185307179586 # field of view [rad], (0, 2 pi]
laser_num_beams: 360        # beams per scan
laser_range_min: 0.05       # nearer returns read range_min [m]
laser_range_max: 6.0        # no return beyond: +inf (REP 117) [m]
laser_range_noise: 0.005    # Gaussian range noise, std. dev. [m]
laser_rate: 10.0            # scans per second [Hz]
laser_x: 0.1                # laser_link in base_link: must equal the URDF's laser_joint [m]
laser_y: 0.0                # [m]
laser_yaw: 0.0              # [rad]
laser_frame: laser_link
# Unplanned obstacles (not in /map) present from the start; more are added, moved and removed at
# run time by visualization_msgs/MarkerArray on ~obstacle_updates (CYLINDER = circle, CUBE = box,
# named by the marker's ns). Entries: {name: a, shape: circle, x: 1.0, y: 0.5, radius: 0.15} or
# {name: b, shape: box, x: 2.0, y: 1.0, yaw: 0.3, length: 0.4, width: 0.2} [m, rad].
obstacles: []
map_frame: map
odom_frame: odom
base_frame: base_link
# Localisation: sim.launch localization:=localize|mapping sets publish_map_to_odom
# false, and the localizer publishes map -> odom instead.
publish_map_to_odom: true
# Calibration error of the simulated robot: its true wheel radius and separation are
# robot.yaml's times (1 + error); the driver's odometry uses robot.yaml's (relative, |e| < 0.5).
wheel_radius_error: 0.0
wheel_separation_error: 0.0
