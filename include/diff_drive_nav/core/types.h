/// \file
/// Small value types shared by the whole core library (ROS-free).
#pragma once

#include <cmath>

namespace diff_drive_nav
{
/// A point in the plane (map frame unless said otherwise).
struct Point2D
{
  double x = 0.0;  ///< [m]
  double y = 0.0;  ///< [m]
};

/// Planar pose of the robot frame in a fixed frame (REP 103: x forward, yaw counter-clockwise).
struct Pose2D
{
  double x = 0.0;      ///< Position x [m]
  double y = 0.0;      ///< Position y [m]
  double theta = 0.0;  ///< Heading (yaw) [rad]
};

/// Whether every coordinate of the pose is a finite number (the one check of a Pose2D).
inline bool isFinite(const Pose2D& pose)
{
  return std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta);
}

/// Whether both coordinates of the point are finite numbers.
inline bool isFinite(const Point2D& point)
{
  return std::isfinite(point.x) && std::isfinite(point.y);
}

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

/// Angles of the two driven wheels (encoder positions), right and left as in WheelSpeeds.
struct WheelAngles
{
  double right = 0.0;  ///< Right wheel angle phi1 [rad], increasing when it drives forward
  double left = 0.0;   ///< Left wheel angle phi2 [rad], increasing when it drives forward
};

}  // namespace diff_drive_nav
