/// \file
/// Small value types shared by the whole core library (ROS-free).
#pragma once

namespace diff_drive_nav
{
/// Planar pose of the robot frame in a fixed frame (REP 103: x forward, yaw counter-clockwise).
struct Pose2D
{
  double x = 0.0;      ///< Position x [m]
  double y = 0.0;      ///< Position y [m]
  double theta = 0.0;  ///< Heading (yaw) [rad]
};

/// Body twist of a unicycle: forward speed and yaw rate.
struct Twist2D
{
  double v = 0.0;      ///< Linear speed along x of the robot frame [m/s]
  double omega = 0.0;  ///< Angular speed about z [rad/s]
};

/// Angular speeds of the two driven wheels (SPEC §1: wheel 1 = right, wheel 2 = left).
struct WheelSpeeds
{
  double right = 0.0;  ///< Right wheel speed phi1_dot [rad/s], positive drives the robot forward
  double left = 0.0;   ///< Left wheel speed phi2_dot [rad/s], positive drives the robot forward
};

}  // namespace diff_drive_nav
