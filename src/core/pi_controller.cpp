#include "diff_drive_nav/core/pi_controller.h"

#include <algorithm>
#include <cmath>

#include "diff_drive_nav/core/robot_params.h"

namespace diff_drive_nav
{
void PiParams::validate() const
{
  requireNonNegative("kp", kp);
  requireNonNegative("ki", ki);
  requirePositive("output_limit", output_limit);
  requireNonNegative("feed_forward", feed_forward);
}

PiController::PiController(const PiParams& params) : params_(params)
{
  params_.validate();
}

double PiController::update(double setpoint, double measured, double dt)
{
  const double error = setpoint - measured;
  if (!std::isfinite(error) || !std::isfinite(dt))
    return 0.0;  // a broken input must not drive, nor poison the integrator
  const double limit = params_.output_limit;
  integral_ += error * std::max(dt, 0.0);
  // Anti-windup by clamping: the integral part alone stays within the output range. A long
  // saturation then leaves at most one supply's worth of stored-up integral, which a large
  // error of the other sign unwinds within the loop's time constant.
  if (params_.ki > 0.0)
    integral_ = std::clamp(integral_, -limit / params_.ki, limit / params_.ki);
  const double output =
      params_.feed_forward * setpoint + params_.kp * error + params_.ki * integral_;
  return std::clamp(output, -limit, limit);
}

}  // namespace diff_drive_nav
