#include "diff_drive_nav/core/angles.h"

#include <cmath>

namespace diff_drive_nav
{
double wrapAngle(double angle)
{
  // std::remainder maps to [-pi, pi]; fold -pi onto +pi to make the interval half-open.
  const double wrapped = std::remainder(angle, 2.0 * M_PI);
  return wrapped <= -M_PI ? wrapped + 2.0 * M_PI : wrapped;
}

}  // namespace diff_drive_nav
