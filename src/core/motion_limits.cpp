#include "diff_drive_nav/core/motion_limits.h"

#include <algorithm>
#include <cmath>

#include "diff_drive_nav/core/robot_params.h"

namespace diff_drive_nav
{
void AccelerationLimits::validate() const
{
  requireNonNegative("max_linear_acceleration", max_linear);
  requireNonNegative("max_angular_acceleration", max_angular);
}

Twist2D limitAcceleration(const Twist2D& target, const Twist2D& previous,
                          const AccelerationLimits& limits, double dt)
{
  const double dv = target.v - previous.v;
  const double domega = target.omega - previous.omega;
  const double step = std::max(dt, 0.0);
  double factor = 1.0;
  if (limits.max_linear > 0.0 && std::abs(dv) > limits.max_linear * step)
    factor = std::min(factor, limits.max_linear * step / std::abs(dv));
  if (limits.max_angular > 0.0 && std::abs(domega) > limits.max_angular * step)
    factor = std::min(factor, limits.max_angular * step / std::abs(domega));
  if (factor >= 1.0)
    return target;
  return {previous.v + factor * dv, previous.omega + factor * domega};
}

}  // namespace diff_drive_nav
