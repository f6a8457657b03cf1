# simulator: the simulated robot (motors, encoders, unicycle, collisions) and its clock.
# The robot's geometry comes from config/robot.yaml. Units: SI, angles in radians.
mode: motors            # motors: /wheel_cmd drives the DC motor models (motor_driver needed);
                        # ideal: /cmd_vel is integrated directly (no motors, no driver; the
                        # simulator then also publishes /odom, odom -> base_link, /joint_states)
x: 0.0                  # initial pose in the map frame [m] (sim.launch sets it from its args)
y: 0.0                  # [m]
theta: 0.0              # [rad]
physics_rate: 400.0     # physics steps per simulated second [Hz], >= 200
wheel_state_rate: 200.0 # /wheel_states (encoders) [Hz]
ground_truth_rate: 50.0 # ~ground_truth and ~collision [Hz]
trail_rate: 2.0         # ~trail (nav_msgs/Path of the true poses) [Hz]
trail_spacing: 0.02     # distance between trail poses [m]
trail_max_poses: 20000  # the oldest poses are dropped beyond this
real_time_factor: 1.0   # simulated seconds per wall second; needs /use_sim_time (then /clock)
wheel_cmd_timeout: 0.5  # no /wheel_cmd for this long -> 0 V, as a motor board's watchdog [s]
cmd_timeout: 0.5        # ideal mode: no /cmd_vel for this long -> stop [s]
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
map_frame: map
odom_frame: odom
base_frame: base_link
