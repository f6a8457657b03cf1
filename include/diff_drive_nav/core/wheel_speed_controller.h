/// \file
/// The motor driver's chain below cmd_vel (SPEC §1): acceleration limits, the wheel-speed
/// transform with curvature-preserving saturation, and one PI loop per wheel.
#pragma once

#include "diff_drive_nav/core/dc_motor.h"
#include "diff_drive_nav/core/motion_limits.h"
#include "diff_drive_nav/core/pi_controller.h"
#include "diff_drive_nav/core/robot_params.h"
#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// Turns a body twist command into the two motor voltages.
class WheelSpeedController
{
public:
  /// \param robot   Geometry and speed limits (config/robot.yaml)
  /// \param pi      Gains and output limit of both wheel loops
  /// \param limits  Acceleration limits on (v, omega)
  WheelSpeedController(const RobotParams& robot, const PiParams& pi,
                       const AccelerationLimits& limits);

  /// One control step. A zero command (after the acceleration ramp) holds both integrators at
  /// zero: the robot is commanded to stop, the proportional part brakes it and nothing winds up.
  /// \param command   Wanted body twist (finite) [m/s, rad/s]
  /// \param measured  Measured wheel speeds [rad/s]
  /// \param dt        Time since the previous step [s]
  /// \return Motor voltages, each within +-output_limit [V]
  WheelVoltages update(const Twist2D& command, const WheelSpeeds& measured, double dt);

  /// Immediate stop: set-points and the acceleration ramp to zero, integrators cleared. The next
  /// update() starts from rest.
  void reset();

  /// Twist after the acceleration and speed limits of the last step.
  const Twist2D& limitedTwist() const { return limited_; }
  /// Wheel speed set-points of the last step [rad/s].
  const WheelSpeeds& setpoints() const { return setpoints_; }
  const PiController& rightLoop() const { return right_; }
  const PiController& leftLoop() const { return left_; }

private:
  RobotParams robot_;
  AccelerationLimits limits_;
  PiController right_;
  PiController left_;
  Twist2D limited_;
  WheelSpeeds setpoints_;
};

}  // namespace diff_drive_nav
