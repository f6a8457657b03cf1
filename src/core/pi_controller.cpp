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
  const double fixed_part = params_.feed_forward * setpoint + params_.kp * error;
  const double candidate = integral_ + error * std::max(dt, 0.0);
  const double unsaturated = fixed_part + params_.ki * candidate;
  // Conditional integration: while saturated, accept only errors that lead out of saturation.
  const bool winding_up = std::abs(unsaturated) > limit && error * unsaturated > 0.0;
  if (!winding_up)
    integral_ = candidate;
  return std::clamp(fixed_part + params_.ki * integral_, -limit, limit);
}

}  // namespace diff_drive_nav
