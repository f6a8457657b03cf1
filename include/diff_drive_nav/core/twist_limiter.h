/// \file
/// The controller's output limiter: speed, wheel-speed and acceleration limits applied so that a
/// binding speed limit slows the robot down along the commanded arc instead of bending it.
#pragma once

#include "diff_drive_nav/core/motion_limits.h"
#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// Limits of the commanded body twist. Speed limits come from config/robot.yaml; the
/// acceleration limits are the controller's own.
struct TwistLimits
{
  double max_linear_speed = 0.5;   ///< |v| limit [m/s], > 0
  double max_angular_speed = 2.0;  ///< |omega| limit [rad/s], > 0
  double max_wheel_speed = 15.0;   ///< Limit of either wheel [rad/s], > 0
  DiffDriveGeometry geometry;      ///< Wheel radius and half axle, for the wheel limit
  /// |dv/dt| [m/s^2] and |domega/dt| [rad/s^2] limits, >= 0, 0 = off.
  AccelerationLimits acceleration{1.0, 4.0};

  /// The speed limits and geometry of the robot, with the default acceleration limits.
  static TwistLimits fromRobot(const RobotParams& robot);

  /// Throws std::invalid_argument naming the first limit that breaks its rule.
  void validate() const;
};

/// Speed and wheel-speed limits: v and omega are scaled by one common factor (saturateTwist,
/// then saturateWheelSpeeds), so the curvature omega / v is kept. The point-to-point error
/// dynamics are linear in (v, omega), so this common scaling only slows the closed loop down
/// along the same path and keeps it stable.
/// \param requested  Twist asked for by a control law (v [m/s], omega [rad/s])
/// \return The scaled twist
Twist2D limitSpeed(const Twist2D& requested, const TwistLimits& limits);

/// limitSpeed, then limitAcceleration from the previous command (the command moves straight
/// towards the request in the (v, omega) plane).
/// \param requested  Twist asked for by a control law (v [m/s], omega [rad/s])
/// \param previous   The command sent one cycle earlier (v [m/s], omega [rad/s])
/// \param dt         Time since that command [s], >= 0
/// \return The limited twist
Twist2D limitTwist(const Twist2D& requested, const Twist2D& previous, double dt,
                   const TwistLimits& limits);

}  // namespace diff_drive_nav
