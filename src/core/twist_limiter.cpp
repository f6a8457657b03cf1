#include "diff_drive_nav/core/twist_limiter.h"

#include "diff_drive_nav/core/kinematics.h"

namespace diff_drive_nav
{
TwistLimits TwistLimits::fromRobot(const RobotParams& robot)
{
  TwistLimits limits;
  limits.max_linear_speed = robot.max_linear_speed;
  limits.max_angular_speed = robot.max_angular_speed;
  limits.max_wheel_speed = robot.max_wheel_speed;
  limits.geometry = robot.geometry();
  return limits;
}

void TwistLimits::validate() const
{
  requirePositive("max_linear_speed", max_linear_speed);
  requirePositive("max_angular_speed", max_angular_speed);
  requirePositive("max_wheel_speed", max_wheel_speed);
  requirePositive("wheel_radius", geometry.wheel_radius);
  requirePositive("wheel_separation / 2", geometry.half_axle);
  acceleration.validate();
}

Twist2D limitSpeed(const Twist2D& requested, const TwistLimits& limits)
{
  const Twist2D body = saturateTwist(requested, limits.max_linear_speed, limits.max_angular_speed);
  const WheelSpeeds wheels =
      saturateWheelSpeeds(inverseKinematics(limits.geometry, body), limits.max_wheel_speed);
  return forwardKinematics(limits.geometry, wheels);
}

Twist2D limitTwist(const Twist2D& requested, const Twist2D& previous, double dt,
                   const TwistLimits& limits)
{
  return limitAcceleration(limitSpeed(requested, limits), previous, limits.acceleration, dt);
}

}  // namespace diff_drive_nav
