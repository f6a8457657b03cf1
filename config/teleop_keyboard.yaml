# teleop_keyboard: drive the robot from a terminal (w/a/s/d or arrows, q/z or +/- speed steps,
# space stops, x or ctrl-c quits). Publishes geometry_msgs/Twist on teleop/cmd_vel. The speed
# levels never exceed max_linear_speed / max_angular_speed of config/robot.yaml.
linear_speed: 0.2    # forward speed at start [m/s]
angular_speed: 1.0   # turn rate at start [rad/s]
linear_step: 0.05    # change of the forward speed per speed step [m/s]; also the lowest level
angular_step: 0.25   # change of the turn rate per speed step [rad/s]; also the lowest level
rate: 10.0           # repeat rate of a non-zero command [Hz]
key_timeout: 0.0     # stop after this key silence [s]; 0 = never. ~0.6 = hold a key to drive
