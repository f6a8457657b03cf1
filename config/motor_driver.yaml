# motor_driver: cmd_vel -> wheel-speed PI loops -> motor voltages, and wheel odometry.
# The robot's geometry and speed limits come from config/robot.yaml. Units: SI, radians.
backend: sim           # sim: /wheel_cmd and /wheel_states (simulator); serial: a motor board
rate: 100.0            # control loop [Hz]
cmd_timeout: 0.5       # no cmd_vel for this long -> set-points to zero, integrators reset [s]
encoder_timeout: 0.25  # no encoder data for this long -> motors to zero, error logged [s]
# Wheel-speed PI, tuned by pole placement on the default motor (K = 1.5 rad/s/V, tau = 0.1 s):
# the PI zero cancels the motor pole (ki / kp = 1 / tau), which leaves a first-order closed loop
# with time constant tau_c = tau / (K kp): no overshoot, 2 % settling at 3.9 tau_c. tau_c = 45 ms
# (kp = 1.4815) is the fastest choice that keeps a saturating 0 -> 10 rad/s step (the 0.5 m/s top
# speed) under 5 % overshoot and 0.2 s settling with 5 ms of loop latency; bench/bench_driver.cpp
# measures the discrete loop: 0 -> 5 rad/s settles in 0.16 s without overshoot.
kp: 1.4815             # [V per rad/s]
ki: 14.815             # [V per rad] = kp / tau
max_voltage: 12.0      # output limit, the motor supply [V]
feed_forward: 0.0      # [V per rad/s] added as feed_forward * set-point; 1 / K = 0.667 to use it
max_linear_acceleration: 0.0   # [m/s^2], 0 = off
max_angular_acceleration: 0.0  # [rad/s^2], 0 = off
odom_frame: odom
base_frame: base_link
right_joint: right_wheel_joint
left_joint: left_wheel_joint
publish_tf: true       # odom -> base_link
pose_covariance_diagonal: [0.001, 0.001, 1000000.0, 1000000.0, 1000000.0, 0.01]
twist_covariance_diagonal: [0.001, 0.001, 1000000.0, 1000000.0, 1000000.0, 0.01]
# Serial backend (docs/serial_protocol.md)
port: /dev/ttyUSB0
baud: 115200
ticks_per_revolution: 4096   # the board's encoder count per wheel revolution
reconnect_period: 1.0        # retry period while the port is gone [s]
