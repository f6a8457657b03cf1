/// \file
/// The one angle-wrap helper of the package; every other component calls it.
#pragma once

namespace diff_drive_nav
{
/// Wraps an angle to the half-open interval (-pi, pi].
/// \param angle  Any finite angle [rad]
/// \return The equivalent angle in (-pi, pi] [rad]; NaN stays NaN.
double wrapAngle(double angle);

/// Shortest signed difference a - b, wrapped to (-pi, pi].
/// \param a  Angle [rad]
/// \param b  Angle [rad]
/// \return wrapAngle(a - b) [rad]
inline double angleDifference(double a, double b)
{
  return wrapAngle(a - b);
}

}  // namespace diff_drive_nav
