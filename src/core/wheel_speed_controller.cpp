#include "diff_drive_nav/core/wheel_speed_controller.h"

#include "diff_drive_nav/core/kinematics.h"

namespace diff_drive_nav
{
WheelSpeedController::WheelSpeedController(const RobotParams& robot, const PiParams& pi,
                                           const AccelerationLimits& limits)
    : robot_(robot), limits_(limits), right_(pi), left_(pi)
{
  robot_.validate();
  limits_.validate();
}

WheelVoltages WheelSpeedController::update(const Twist2D& command, const WheelSpeeds& measured,
                                           double dt)
{
  const Twist2D bounded = saturateTwist(command, robot_.max_linear_speed, robot_.max_angular_speed);
  const Twist2D ramped = limitAcceleration(bounded, limited_, limits_, dt);
  const DiffDriveGeometry geometry = robot_.geometry();
  setpoints_ = saturateWheelSpeeds(inverseKinematics(geometry, ramped), robot_.max_wheel_speed);
  // The ramp continues from what the wheels are actually asked for.
  limited_ = forwardKinematics(geometry, setpoints_);

  double loop_dt = dt;
  if (setpoints_.right == 0.0 && setpoints_.left == 0.0)
  {
    // Commanded to stop: no integral action, the proportional part brakes the wheels.
    right_.reset();
    left_.reset();
    loop_dt = 0.0;
  }
  return {right_.update(setpoints_.right, measured.right, loop_dt),
          left_.update(setpoints_.left, measured.left, loop_dt)};
}

void WheelSpeedController::reset()
{
  right_.reset();
  left_.reset();
  limited_ = Twist2D();
  setpoints_ = WheelSpeeds();
}

}  // namespace diff_drive_nav
