/// \file
/// Differential-drive kinematics of SPEC §1: the wheel-speed transform, its inverse,
/// curvature-preserving wheel-speed saturation and exact-arc integration of the unicycle.
#pragma once

#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// Body twist from wheel speeds: v = r (phi1 + phi2) / 2, omega = r (phi1 - phi2) / (2 l).
/// \param geometry  Wheel radius r [m] and half axle l [m]
/// \param wheels    Right (phi1) and left (phi2) wheel speeds [rad/s]
/// \return Body twist (v [m/s], omega [rad/s])
Twist2D forwardKinematics(const DiffDriveGeometry& geometry, const WheelSpeeds& wheels);

/// Wheel speeds from a body twist: phi1 = (v + l omega) / r, phi2 = (v - l omega) / r.
/// \param geometry  Wheel radius r [m] and half axle l [m]
/// \param twist     Body twist (v [m/s], omega [rad/s])
/// \return Right and left wheel speeds [rad/s]
WheelSpeeds inverseKinematics(const DiffDriveGeometry& geometry, const Twist2D& twist);

/// Limits both wheels to |speed| <= max_wheel_speed by scaling them with one common factor, so
/// the ratio of the wheel speeds, and with it the curvature omega / v, is kept: the robot slows
/// down along the commanded arc instead of leaving it (which clamping v and omega apart does).
/// \param wheels           Requested wheel speeds [rad/s]
/// \param max_wheel_speed  Limit of either wheel [rad/s], > 0
/// \return The wheel speeds scaled by min(1, max_wheel_speed / max(|right|, |left|))
WheelSpeeds saturateWheelSpeeds(const WheelSpeeds& wheels, double max_wheel_speed);

/// Scales v and omega by one common factor so that |v| <= max_linear_speed and
/// |omega| <= max_angular_speed; the curvature omega / v is kept.
/// \param twist              Requested twist (v [m/s], omega [rad/s])
/// \param max_linear_speed   Limit of |v| [m/s], > 0
/// \param max_angular_speed  Limit of |omega| [rad/s], > 0
/// \return The scaled twist
Twist2D saturateTwist(const Twist2D& twist, double max_linear_speed, double max_angular_speed);

/// Below this |omega * dt| [rad] the arc is integrated with its series expansion (the
/// straight-line limit), avoiding the 0/0 of sin(omega dt) / omega.
constexpr double kStraightLineTurnThreshold = 1e-9;

/// Exact integration of the unicycle (x_dot = v cos, y_dot = v sin, theta_dot = omega) for a
/// twist held constant over dt: the robot moves on a circular arc of radius v / omega
/// (a straight line when omega ~ 0). The result heading is wrapped to (-pi, pi].
/// \param pose   Pose at the start of the step (x [m], y [m], theta [rad])
/// \param twist  Constant body twist over the step (v [m/s], omega [rad/s])
/// \param dt     Step length [s], may be any size
/// \return Pose at the end of the step
Pose2D integrateUnicycle(const Pose2D& pose, const Twist2D& twist, double dt);

/// A pose given in a frame, expressed in that frame's parent: frame * local (e.g. the laser's
/// pose in the map from the robot's pose and the laser's mount on the robot).
/// \param frame  Pose of the frame in the parent (x [m], y [m], theta [rad])
/// \param local  Pose in the frame (x [m], y [m], theta [rad])
/// \return The pose in the parent, heading wrapped to (-pi, pi]
Pose2D composePoses(const Pose2D& frame, const Pose2D& local);

}  // namespace diff_drive_nav
