#include "diff_drive_nav/core/dc_motor.h"

#include <algorithm>
#include <cmath>

#include "diff_drive_nav/core/robot_params.h"

namespace diff_drive_nav
{
void DcMotorParams::validate() const
{
  requirePositive("motor_gain", gain);
  requirePositive("motor_time_constant", time_constant);
  requirePositive("max_voltage", max_voltage);
}

double saturateVoltage(const DcMotorParams& params, double voltage)
{
  if (std::isnan(voltage))
    return 0.0;
  return std::clamp(voltage, -params.max_voltage, params.max_voltage);
}

MotorStep stepMotor(const DcMotorParams& params, double speed, double voltage, double dt)
{
  const double steady = params.gain * saturateVoltage(params, voltage);
  const double tau = params.time_constant;
  // 1 - exp(-dt / tau) through expm1: exact for the tiny steps of a fast physics loop too.
  const double settled_fraction = -std::expm1(-std::max(dt, 0.0) / tau);
  const double transient = speed - steady;
  MotorStep step;
  step.speed = steady + transient * (1.0 - settled_fraction);
  step.angle = steady * dt + transient * tau * settled_fraction;
  return step;
}

}  // namespace diff_drive_nav
