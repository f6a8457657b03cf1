/// \file
/// The robot's physical parameters (config/robot.yaml), validated in one place.
#pragma once

#include <string>

#include "diff_drive_nav/core/validation.h"  // requirePositive, requireNonNegative

namespace diff_drive_nav
{
/// Geometry of a differential drive: what the wheel-speed transform needs (SPEC §1).
struct DiffDriveGeometry
{
  double wheel_radius = 0.05;  ///< Wheel radius r [m]
  double half_axle = 0.15;     ///< Half axle length l, wheel centre to robot centre [m]
};

/// The robot parameters every node reads (config/robot.yaml). Defaults equal the YAML's values
/// (a unit test checks it), so a node started without the file behaves the same.
struct RobotParams
{
  double wheel_radius = 0.05;      ///< r [m], > 0
  double wheel_separation = 0.30;  ///< 2 l, distance between the wheel centres [m], > 0
  double robot_radius = 0.20;      ///< R, radius of the circle enclosing the robot [m], > 0
  double max_linear_speed = 0.5;   ///< Speed limit of the body [m/s], > 0
  double max_angular_speed = 2.0;  ///< Yaw-rate limit of the body [rad/s], > 0
  double max_wheel_speed = 15.0;   ///< Wheel speed limit [rad/s], > 0

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;

  /// The wheel-speed transform's geometry (r, l = wheel_separation / 2).
  DiffDriveGeometry geometry() const { return {wheel_radius, 0.5 * wheel_separation}; }
};

}  // namespace diff_drive_nav
