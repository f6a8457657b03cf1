# The robot's physical parameters, read by every node that needs them (loaded at the launch
# file's namespace, so each node sees them as relative names; a private ~name overrides one).
# Units: SI, angles in radians. The URDF (urdf/diff_drive_robot.urdf) must agree with the
# wheel radius and separation: test/test_robot_description.cpp checks it.
wheel_radius: 0.05        # r [m]
wheel_separation: 0.30    # 2 l, between the wheel centres [m]
robot_radius: 0.20        # R, circle that encloses the robot [m] (obstacle inflation)
max_linear_speed: 0.5     # [m/s]
max_angular_speed: 2.0    # [rad/s]
max_wheel_speed: 15.0     # [rad/s], either wheel; saturation keeps the curvature
