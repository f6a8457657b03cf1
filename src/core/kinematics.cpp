#include "diff_drive_nav/core/kinematics.h"

#include <algorithm>
#include <cmath>

#include "diff_drive_nav/core/angles.h"

namespace diff_drive_nav
{
Twist2D forwardKinematics(const DiffDriveGeometry& geometry, const WheelSpeeds& wheels)
{
  const double r = geometry.wheel_radius;
  return {r * (wheels.right + wheels.left) / 2.0,
          r * (wheels.right - wheels.left) / (2.0 * geometry.half_axle)};
}

WheelSpeeds inverseKinematics(const DiffDriveGeometry& geometry, const Twist2D& twist)
{
  const double turn = geometry.half_axle * twist.omega;
  return {(twist.v + turn) / geometry.wheel_radius, (twist.v - turn) / geometry.wheel_radius};
}

namespace
{
/// The largest factor in (0, 1] that brings |value| within limit.
double limitFactor(double value, double limit)
{
  const double magnitude = std::abs(value);
  return magnitude > limit ? limit / magnitude : 1.0;
}
}  // namespace

WheelSpeeds saturateWheelSpeeds(const WheelSpeeds& wheels, double max_wheel_speed)
{
  const double scale = std::min(limitFactor(wheels.right, max_wheel_speed),
                                limitFactor(wheels.left, max_wheel_speed));
  return {wheels.right * scale, wheels.left * scale};
}

Twist2D saturateTwist(const Twist2D& twist, double max_linear_speed, double max_angular_speed)
{
  const double scale =
      std::min(limitFactor(twist.v, max_linear_speed), limitFactor(twist.omega, max_angular_speed));
  return {twist.v * scale, twist.omega * scale};
}

Pose2D integrateUnicycle(const Pose2D& pose, const Twist2D& twist, double dt)
{
  const double turn = twist.omega * dt;
  const double distance = twist.v * dt;
  // Displacement along the chord of the arc, in the frame of the start heading:
  // forward = (v / omega) sin(turn), left = (v / omega) (1 - cos(turn)).
  double forward = 0.0;
  double left = 0.0;
  if (std::abs(turn) < kStraightLineTurnThreshold)
  {
    forward = distance * (1.0 - turn * turn / 6.0);
    left = distance * turn / 2.0;
  }
  else
  {
    const double radius = twist.v / twist.omega;
    forward = radius * std::sin(turn);
    // 1 - cos(turn) written as 2 sin^2(turn / 2): no cancellation for small turns.
    const double half_turn_sine = std::sin(turn / 2.0);
    left = radius * 2.0 * half_turn_sine * half_turn_sine;
  }
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  return {pose.x + c * forward - s * left, pose.y + s * forward + c * left,
          wrapAngle(pose.theta + turn)};
}

Pose2D composePoses(const Pose2D& frame, const Pose2D& local)
{
  const double c = std::cos(frame.theta), s = std::sin(frame.theta);
  return {frame.x + c * local.x - s * local.y, frame.y + s * local.x + c * local.y,
          wrapAngle(frame.theta + local.theta)};
}

}  // namespace diff_drive_nav
