/// \file
/// Acceleration limits on the body twist (v, omega), applied before the wheel-speed transform.
#pragma once

#include "diff_drive_nav/core/types.h"

namespace diff_drive_nav
{
/// Limits of the body acceleration; 0 switches a limit off.
struct AccelerationLimits
{
  double max_linear = 0.0;   ///< |dv/dt| limit [m/s^2], >= 0, 0 = off
  double max_angular = 0.0;  ///< |domega/dt| limit [rad/s^2], >= 0, 0 = off

  /// Throws std::invalid_argument naming the first parameter that breaks its rule.
  void validate() const;
};

/// Moves from previous towards target by at most the allowed change in dt. Both components are
/// scaled by one common factor, so the twist moves on the straight line from previous to target
/// in the (v, omega) plane: starting from rest, the commanded curvature is kept while it ramps.
/// \param target    Wanted twist (v [m/s], omega [rad/s])
/// \param previous  Twist of the previous step
/// \param limits    Acceleration limits (0 = that component is unlimited)
/// \param dt        Step length [s], >= 0
/// \return The limited twist; target itself when no limit is active
Twist2D limitAcceleration(const Twist2D& target, const Twist2D& previous,
                          const AccelerationLimits& limits, double dt);

}  // namespace diff_drive_nav
